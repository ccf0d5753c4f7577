// The stroke → command glue (ops/stroke_command.hpp, spec/refine.md REF-50 … REF-52): what a
// stroke's preview shows is what its change touches, and the change is named by what it touched.
#include <doctest/doctest.h>

#include <algorithm>
#include <set>

#include "ops/stroke_command.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

namespace {

// 40 × 40 grid, 4 × 4 blocks (100 supervertices), five supervertices a region (20 regions).
ops::History grid() { return testing::segmented_grid(40, 40, 4, 5); }

// Vertices along the grid's first row of blocks: the stroke crosses `regions` regions.
std::vector<model::VertexIndex> stroke_over(const model::Document& doc, std::size_t regions) {
  std::vector<model::VertexIndex> out;
  std::set<model::RegionId> seen;
  for (model::VertexIndex v = 0; v < 40; ++v) {
    const auto r = doc.region_of(doc.segmentation()->supervertex_of(v));
    if (!seen.contains(r) && seen.size() == regions) break;
    seen.insert(r);
    out.push_back(v);
  }
  return out;
}

std::set<model::SupervertexIndex> members(const model::RegionEntry& r) { return {r.supervertices.begin(), r.supervertices.end()}; }

// The regions whose supervertices differ between `before` and `after`, or that exist in one only.
std::set<model::RegionId> changed_regions(const model::Document& before, const model::Document& after) {
  std::set<model::RegionId> out;
  for (const auto id : before.region_ids_sorted()) {
    const auto* a = after.region(id);
    if (!a || members(*a) != members(*before.region(id))) out.insert(id);
  }
  for (const auto id : after.region_ids_sorted())
    if (!before.region(id)) out.insert(id);
  return out;
}

Result<const ops::Change*> run(ops::History& h, const ops::EditCommand& command) {
  return h.edit(testing::meta(command.title.c_str()), [&](ops::ChangeBuilder& b) -> Status {
    auto said = command.edit(b);
    return said ? Status{} : Status{said.error()};
  });
}

}  // namespace

TEST_CASE("REF-51: a merge stroke's preview is the set of regions its change merges, titled by their number (OP-30)") {
  auto h = grid();
  const model::Document before = h.current();
  const ops::VertexStroke stroke{stroke_over(before, 2)};
  auto touch = ops::stroke_touch(before, ops::StrokeTool::merge, stroke);
  REQUIRE(touch);
  CHECK(touch->regions.size() == 2);
  auto done = run(h, ops::stroke_command(ops::StrokeTool::merge, stroke));
  REQUIRE(done);
  CHECK((*done)->title == "Merge 2 regions");
  CHECK(changed_regions(before, h.current()) == std::set<model::RegionId>(touch->regions.begin(), touch->regions.end()));
}

TEST_CASE("REF-51: an extract stroke's preview is the set of supervertices its change moves") {
  auto h = grid();
  const model::Document before = h.current();
  const ops::VertexStroke stroke{{0, 4}};  // two supervertices of the first region
  auto touch = ops::stroke_touch(before, ops::StrokeTool::extract, stroke);
  REQUIRE(touch);
  REQUIRE(touch->supervertices.size() == 2);
  auto done = run(h, ops::stroke_command(ops::StrokeTool::extract, stroke));
  REQUIRE(done);
  CHECK((*done)->title == "Extract 2 supervertices");
  std::set<model::SupervertexIndex> moved;
  for (model::SupervertexIndex s = 0; s < before.supervertex_count(); ++s)
    if (before.region_of(s) != h.current().region_of(s)) moved.insert(s);
  CHECK(moved == std::set<model::SupervertexIndex>(touch->supervertices.begin(), touch->supervertices.end()));
}

TEST_CASE("REF-51: a split stroke's preview is the region it splits and its two end supervertices") {
  auto h = grid();
  const model::Document before = h.current();
  const ops::VertexStroke stroke{{0, 16}};  // the first and last supervertex of the first region
  auto touch = ops::stroke_touch(before, ops::StrokeTool::split, stroke);
  REQUIRE(touch);
  REQUIRE(touch->regions.size() == 1);
  CHECK(touch->supervertices == std::vector<model::SupervertexIndex>{0, 4});
  auto done = run(h, ops::stroke_command(ops::StrokeTool::split, stroke));
  REQUIRE(done);
  CHECK((*done)->title == "Split region");
  // Whatever moved was in the previewed region, and the ends are apart.
  const auto& region = before.region(touch->regions[0])->supervertices;
  for (model::SupervertexIndex s = 0; s < before.supervertex_count(); ++s)
    if (before.region_of(s) != h.current().region_of(s)) CHECK(std::find(region.begin(), region.end(), s) != region.end());
  CHECK(h.current().region_of(0) != h.current().region_of(4));
}

TEST_CASE("OP-30: a label command names its change by the label's name, whether given by name or id") {
  auto h = grid();
  const auto& labels = h.current().labels();
  REQUIRE_FALSE(labels.empty());
  const model::Label label = labels.begin()->second;
  ops::RegionChoice choice;
  choice.regions = {h.current().region_ids_sorted().back()};
  auto done = run(h, ops::label_command(choice, model::id_to_hex(raw(label.id)), std::nullopt, false));
  REQUIRE(done);
  CHECK((*done)->title == "Label " + label.name);
}

TEST_CASE("OP-30: a title a command gives that breaks CHG-5 fails the edit and records nothing") {
  auto h = grid();
  const std::size_t changes = h.changes().size();
  auto done = h.edit(testing::meta("Fine"), [](ops::ChangeBuilder& b) -> Status {
    SM_TRY(b.set_metadata("k", "v"));
    b.name(std::string("bad\0title", 9));
    return {};
  });
  CHECK_FALSE(done);
  CHECK(h.changes().size() == changes);
  CHECK_FALSE(h.current().metadata().contains("k"));
}
