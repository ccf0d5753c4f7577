// The label bar's keys and the label search (app/label_keys, spec/app.md APP-31, APP-32).
#include <doctest/doctest.h>

#include "app/label_keys.hpp"
#include "ops/label_set.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

namespace {

ops::History with_labels(const std::vector<std::string>& names) {
  auto h = testing::segmented_grid(8, 8, 4, 1);
  auto done = h.edit(testing::meta("Labels"), [&](ops::ChangeBuilder& b) -> Status {
    for (const auto& n : names)
      if (!b.document().label_by_name(n))
        if (auto id = ops::create_label(b, ops::LabelSpec{n, {}, {}, {}}); !id) return id.error();
    return {};
  });
  REQUIRE(done);
  return h;
}

std::vector<std::string> names(const model::Document& doc, const std::vector<model::LabelId>& ids) {
  std::vector<std::string> out;
  for (const auto id : ids) out.push_back(doc.label(id)->name);
  return out;
}

}  // namespace

TEST_CASE("APP-31: a label created in the app takes the first free key, and keeps it as more labels come") {
  app::LabelKeys keys;
  CHECK(keys.pin_to_free_slot("table") == 1);
  for (const char* n : {"chair", "plant", "floor"}) keys.pin_to_free_slot(n);
  CHECK(keys.slot_of("table") == 1);
  CHECK(keys.slot_of("floor") == 4);
  auto h = with_labels({"table", "chair", "plant", "floor"});
  CHECK(keys.label(h.current(), 1) == h.current().label_by_name("table")->id);
  CHECK(keys.label(h.current(), 4) == h.current().label_by_name("floor")->id);
  CHECK_FALSE(keys.label(h.current(), 5));
}

TEST_CASE("APP-31: loading a large label table leaves the keys where they were") {
  app::LabelKeys keys;
  keys.pin(1, "table");
  keys.pin(2, "chair");
  std::vector<std::string> table{";amps", "ac unit", "additional printer", "aid", "table", "chair", "sofa"};
  auto h = with_labels(table);
  CHECK(keys.label(h.current(), 1) == h.current().label_by_name("table")->id);
  CHECK(keys.label(h.current(), 2) == h.current().label_by_name("chair")->id);
  CHECK_FALSE(keys.label(h.current(), 3));
}

TEST_CASE("APP-31: a label has one key: pinning it elsewhere moves it, the pins round-trip as lines") {
  app::LabelKeys keys;
  keys.pin(3, "wall");
  keys.pin(7, "wall");
  CHECK(keys.pinned(3).empty());
  CHECK(keys.slot_of("wall") == 7);
  keys.pin(1, "door");
  const auto back = app::LabelKeys::from_lines(keys.to_lines());
  CHECK(back.slot_of("wall") == 7);
  CHECK(back.slot_of("door") == 1);
  keys.unpin(7);
  CHECK_FALSE(keys.slot_of("wall"));
  for (int s = 1; s <= 9; ++s) keys.pin(s, "l" + std::to_string(s));
  CHECK_FALSE(keys.pin_to_free_slot("more"));
}

TEST_CASE("APP-32: the label search ranks exact, then prefix, then word prefix, then substring matches") {
  auto h = with_labels({"arc sofa", "sofa chair", "sofa", "loveseat", "pillow sofa", "sofabed"});
  CHECK(names(h.current(), app::ranked_labels(h.current(), "Sofa")) ==
        std::vector<std::string>{"sofa", "sofa chair", "sofabed", "arc sofa", "pillow sofa"});
  CHECK(names(h.current(), app::ranked_labels(h.current(), "ofa")) ==
        std::vector<std::string>{"arc sofa", "pillow sofa", "sofa", "sofa chair", "sofabed"});
  CHECK(app::ranked_labels(h.current(), "").size() == h.current().labels().size());
}

TEST_CASE("APP-31: a document of at most nine labels fills the free keys alphabetically, a larger one fills none") {
  auto small = with_labels({"wall", "chair", "table"});
  app::LabelKeys keys;
  keys.pin(2, "sofa");
  CHECK(keys.adopt_small_label_set(small.current()));
  CHECK(keys.slot_of("chair") == 1);
  CHECK(keys.slot_of("sofa") == 2);
  CHECK(keys.slot_of("table") == 3);
  CHECK(keys.slot_of("wall") == 4);
  CHECK_FALSE(keys.adopt_small_label_set(small.current()));  // already so
  std::vector<std::string> many;
  for (int i = 0; i < 12; ++i) many.push_back("l" + std::to_string(10 + i));
  app::LabelKeys fresh;
  CHECK_FALSE(fresh.adopt_small_label_set(with_labels(many).current()));
  for (int s = 1; s <= 9; ++s) CHECK(fresh.pinned(s).empty());
}
