// Label colours that tell the truth (spec/refine.md REF-52, REF-53): a class a table assigns
// shows, and a label without a class is never the grey of unlabelled surface.
#include <doctest/doctest.h>

#include "ops/label_set.hpp"
#include "ops/scannet_categories.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

namespace {
Status load(ops::History& h, std::vector<ops::LabelSpec> specs) {
  auto done = h.edit(testing::meta("Load labels"), [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::import_labels(b, specs);
    return r ? Status{} : Status{r.error()};
  });
  return done ? Status{} : Status{done.error()};
}
model::Rgb8 rgb(std::array<std::uint8_t, 3> c) { return {c[0], c[1], c[2]}; }
}  // namespace

TEST_CASE("REF-52: a label table that gives a label its class recolours it in the class's colour, unless its colour was chosen") {
  auto h = testing::segmented_grid(8, 8, 4, 1);
  REQUIRE(load(h, {{"bed", {}, {}, {}}, {"lamp", model::Rgb8{1, 2, 3}, {}, {}}, {"old", model::Rgb8{128, 128, 128}, {}, {}}}).ok());
  CHECK(h.current().label_by_name("bed")->color == ops::default_label_color("bed", std::nullopt));
  ops::LabelSpec bed{"bed", {}, 4, 157}, lamp{"lamp", {}, 35, 144}, old{"old", {}, 7, 5};
  REQUIRE(load(h, {bed, lamp, old}).ok());
  CHECK(h.current().label_by_name("bed")->nyu40_id == 4);
  CHECK(h.current().label_by_name("bed")->color == rgb(ops::nyu40_color(4)));
  CHECK(h.current().label_by_name("old")->color == rgb(ops::nyu40_color(7)));  // the grey of older imports
  CHECK(h.current().label_by_name("lamp")->color == model::Rgb8{1, 2, 3});     // chosen by hand: kept
}

TEST_CASE("REF-53: a new label without a class is coloured by its name, not grey") {
  const model::Rgb8 c = ops::default_label_color("shelf", std::nullopt);
  CHECK(c != model::Rgb8{128, 128, 128});
  CHECK(c != model::Rgb8{160, 160, 160});
}
