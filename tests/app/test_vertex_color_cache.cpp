// The app's colour cache (app/vertex_color_cache): after a change it reports exactly the
// vertices whose colour changed, and holds what ops::vertex_colors gives (APP-3).
#include <doctest/doctest.h>

#include <set>

#include "app/vertex_color_cache.hpp"
#include "ops/refine.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

namespace {

std::set<std::size_t> changed_vertices(const std::vector<model::Rgb8>& before, const std::vector<model::Rgb8>& after) {
  std::set<std::size_t> changed;
  for (std::size_t v = 0; v < after.size(); ++v)
    if (before[v] != after[v]) changed.insert(v);
  return changed;
}

// Every changed vertex lies in a reported run, and the cache equals a fresh computation.
void check_update(app::VertexColorCache& cache, const model::Document& doc, ops::ColorBy by,
                  const std::vector<model::Rgb8>& before) {
  const auto runs = cache.update(doc, by, 0);
  const auto fresh = ops::vertex_colors(doc, by);
  CHECK(cache.colors() == fresh);
  std::set<std::size_t> reported;
  for (const auto& r : runs)
    for (std::size_t v = r.first; v < r.first + r.count; ++v) reported.insert(v);
  CHECK(reported == changed_vertices(before, fresh));  // gap 0: the runs are exactly the changes
}

}  // namespace

TEST_CASE("APP-3 the colour cache re-uploads exactly the vertices a merge or a label recolours") {
  ops::History doc = testing::segmented_grid(40, 40, 5, 4);
  app::VertexColorCache cache;
  const auto first = cache.update(doc.current(), ops::ColorBy::region, 0);
  REQUIRE(first.size() == 1);
  CHECK(first.front().count == doc.current().mesh().vertex_count());  // the first upload is everything

  auto before = cache.colors();
  const auto regions = doc.current().region_ids_sorted();
  REQUIRE(regions.size() >= 3);
  auto merged = doc.edit(testing::meta("Merge"), [&](ops::ChangeBuilder& b) -> Status {
    const std::vector<model::RegionId> pair{regions[1], regions[2]};
    auto r = ops::merge_regions(b, pair);
    return r ? Status{} : Status{r.error()};
  });
  REQUIRE(merged);
  check_update(cache, doc.current(), ops::ColorBy::region, before);
  CHECK_FALSE(cache.colors() == before);

  // A change of mode uploads everything; then a label recolours its region's vertices only.
  before = cache.colors();
  CHECK(cache.update(doc.current(), ops::ColorBy::label, 0).front().count == doc.current().mesh().vertex_count());
  before = cache.colors();
  auto labelled = doc.edit(testing::meta("Label"), [&](ops::ChangeBuilder& b) -> Status {
    auto label = b.create_label("colour cache test", {200, 30, 30});
    if (!label) return label.error();
    return b.set_region_label(regions[0], *label);
  });
  REQUIRE(labelled);
  check_update(cache, doc.current(), ops::ColorBy::label, before);
  // Undo restores the colours, through the same path.
  before = cache.colors();
  REQUIRE(doc.undo(testing::meta("Undo")));
  check_update(cache, doc.current(), ops::ColorBy::label, before);
}
