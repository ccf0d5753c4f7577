#include <doctest/doctest.h>

#include <set>

#include "model/ids.hpp"
#include "ops/uuid_generator.hpp"

using namespace sm::model;

TEST_CASE("a UUID prints as 8-4-4-4-12 hex and parses back") {
  sm::ops::UuidGenerator gen(7);
  const Uuid u = gen.next();
  const std::string text = u.to_string();
  CHECK(text.size() == 36);
  CHECK(text[14] == '4');  // version 4
  auto back = Uuid::parse(text);
  REQUIRE(back);
  CHECK(*back == u);
  CHECK_FALSE(Uuid::parse("not-a-uuid"));
  CHECK_FALSE(Uuid::parse("zzzzzzzz-zzzz-4zzz-8zzz-zzzzzzzzzzzz"));
}

TEST_CASE("entity ids derived from distinct changes or ordinals are distinct and never 0") {
  sm::ops::UuidGenerator gen(11);
  std::set<std::uint64_t> seen;
  for (int c = 0; c < 100; ++c) {
    const Uuid change = gen.next();
    for (std::uint32_t k = 0; k < 100; ++k) {
      const std::uint64_t id = derive_entity_id(change, k);
      CHECK(id != 0);
      seen.insert(id);
    }
  }
  CHECK(seen.size() == 10000);
}

TEST_CASE("entity ids print as 16 hex digits and parse back") {
  CHECK(id_to_hex(0xABCull) == "0000000000000abc");
  CHECK(id_from_hex("0000000000000abc") == 0xABCull);
  CHECK_FALSE(id_from_hex("xyz"));
  CHECK_FALSE(id_from_hex("12345678901234567"));
}
