// Region colours that tell neighbours apart (ops/region_palette.hpp, spec/refine.md REF-54).
#include <doctest/doctest.h>

#include <cmath>

#include "ops/generate.hpp"
#include "ops/region_palette.hpp"
#include "ops/segment.hpp"
#include "ops/vertex_colors.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

namespace {
double distance(const model::Rgb8& a, const model::Rgb8& b) {
  const double dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return std::sqrt(dr * dr + dg * dg + db * db);
}

// How many pairs of regions that share an edge are closer in colour than kPaletteApart.
std::size_t clashes(const model::Document& doc) {
  const auto adjacency = ops::supervertex_adjacency(doc.mesh(), *doc.segmentation());
  const auto palette = ops::region_palette(doc, adjacency);
  std::size_t n = 0;
  for (const auto& [a, b] : adjacency.pairs) {
    const auto ra = doc.region_of(a), rb = doc.region_of(b);
    if (ra != rb) n += distance(palette.at(ra), palette.at(rb)) < ops::kPaletteApart;
  }
  return n;
}
}  // namespace

TEST_CASE("REF-54: on a grid of 400 one-supervertex regions no two regions that share an edge have close colours") {
  const auto h = testing::segmented_grid(80, 80, 4, 1);
  REQUIRE(h.current().region_count() == 400);
  CHECK(clashes(h.current()) == 0);
}

TEST_CASE("REF-54: on a generated, segmented room no two neighbouring regions have close colours, and the view's "
          "region colours are the palette's") {
  ops::GenerateRequest request;
  request.scene.seed = 4;
  request.scene.target_vertices = 30000;
  request.frames.count = 0;
  auto scene = ops::generate(request);
  REQUIRE(scene);
  auto h = ops::scene_document(*scene, request);
  auto done = h.edit(testing::meta("Segment"), [](ops::ChangeBuilder& b) -> Status {
    auto r = ops::segment(b, ops::SegmentRequest{});
    return r ? Status{} : Status{r.error()};
  });
  REQUIRE(done);
  const model::Document& doc = h.current();
  REQUIRE(doc.region_count() > 20);
  CHECK(clashes(doc) == 0);
  const auto palette = ops::region_palette(doc, ops::supervertex_adjacency(doc.mesh(), *doc.segmentation()));
  const auto colors = ops::vertex_colors(doc, ops::ColorBy::region);
  for (model::VertexIndex v = 0; v < colors.size(); v += 997) CHECK(colors[v] == palette.at(doc.region_of_vertex(v)));
}

TEST_CASE("REF-54: supervertex adjacency lists each pair of supervertices sharing an edge once, smaller first") {
  const auto h = testing::segmented_grid(8, 8, 4, 1);  // 2 × 2 blocks: every pair touches (diagonals through a triangle)
  const auto adjacency = ops::supervertex_adjacency(h.current().mesh(), *h.current().segmentation());
  for (const auto& [a, b] : adjacency.pairs) CHECK(a < b);
  CHECK(adjacency.pairs.size() >= 4);
  CHECK(adjacency.pairs.size() <= 6);
}
