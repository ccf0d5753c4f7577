// Region ids by prefix, the way git names commits (spec/cli.md CLI-44).
#include <doctest/doctest.h>

#include "ops/region_table.hpp"

using namespace sm;
using ops::RegionId;

TEST_CASE("CLI-44: a unique prefix finds its id, an ambiguous one lists the matches, none is zero-padded") {
  const std::vector<RegionId> ids{RegionId{0x00000000b4a7f37aull}, RegionId{0x1f0c000000000001ull},
                                  RegionId{0xb4a7f37a00000001ull}, RegionId{0xb4a7f37a00000002ull},
                                  RegionId{0xc0ffee0000000000ull}};
  auto c = ops::find_region_id(ids, "c0ff");
  REQUIRE(c);
  CHECK(*c == RegionId{0xc0ffee0000000000ull});
  CHECK(*ops::find_region_id(ids, "C0FFEE") == RegionId{0xc0ffee0000000000ull});  // case does not matter
  // "b4a7f37a" is the start of two ids, not 00000000b4a7f37a padded.
  auto ambiguous = ops::find_region_id(ids, "b4a7f37a");
  REQUIRE_FALSE(ambiguous);
  CHECK(ambiguous.error().what().find("ambiguous") != std::string::npos);
  CHECK(ambiguous.error().what().find("b4a7f37a00000001") != std::string::npos);
  CHECK(ambiguous.error().what().find("b4a7f37a00000002") != std::string::npos);
  CHECK(*ops::find_region_id(ids, "b4a7f37a00000002") == RegionId{0xb4a7f37a00000002ull});
  CHECK(*ops::find_region_id(ids, "0000") == RegionId{0x00000000b4a7f37aull});
  // The 16 digits name an id as it is, listed or not (its existence is the verb's to check).
  CHECK(*ops::find_region_id(ids, "0123456789abcdef") == RegionId{0x0123456789abcdefull});
  CHECK(ops::find_region_id(ids, "1f0").error().what().find("too short") != std::string::npos);
  CHECK(ops::find_region_id(ids, "dead").error().code == ErrorCode::not_found);
  CHECK_FALSE(ops::find_region_id(ids, "1f0c…"));
  CHECK_FALSE(ops::find_region_id(ids, "0123456789abcdef0"));
  CHECK_FALSE(ops::find_region_id({}, "abcd"));
}
