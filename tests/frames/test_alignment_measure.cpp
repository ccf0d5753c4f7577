// The no-truth measure of `eval align` (spec/frames2d.md FR2D-60 … FR2D-63) on hand-made frames
// whose figures are known, and the photo edge map's dark border.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "algorithms/alignment_measure.hpp"
#include "algorithms/label_boundaries.hpp"
#include "algorithms/photo_edges.hpp"

using namespace sm;

namespace {

// 648 × 484: half a ScanNet photo, so the measure's lengths are halved (interior 12 px, cap 10,
// chords longer than 6 px, objects of 125 px).
constexpr int kW = 648, kH = 484;
std::size_t at(int x, int y) { return static_cast<std::size_t>(y * kW + x); }

struct HandMade {
  std::vector<std::int32_t> projected = std::vector<std::int32_t>(kW * kH, 0), aligned;
  std::vector<float> depth = std::vector<float>(kW * kH, 1.0f);
  algo::EdgeMap edges;
  HandMade() {
    // Object 0 (1 m away) left of x = 300, object 1 (3 m) right of it: an occlusion contour.
    for (int y = 0; y < kH; ++y)
      for (int x = 300; x < kW; ++x) projected[at(x, y)] = 1, depth[at(x, y)] = 3.0f;
    edges.width = kW, edges.height = kH;
    edges.edges.assign(kW * kH, 0);
    edges.valid.assign(kW * kH, 1);
  }
  algo::AlignmentFigures measure() {
    edges.distance = algo::edge_distance(kW, kH, edges.edges);
    return algo::measure_alignment(projected, depth, aligned, edges);
  }
};

}  // namespace

TEST_CASE("FR2D-61/62: a boundary moved 4 px onto the photo's edge: distances known, nothing lost, no chord") {
  HandMade f;
  for (int y = 0; y < kH; ++y) f.edges.edges[at(304, y)] = 1;
  f.aligned = f.projected;
  for (int y = 0; y < kH; ++y)
    for (int x = 300; x < 304; ++x) f.aligned[at(x, y)] = 0;
  const auto m = f.measure();
  // Before: the boundary's two columns 299 and 300 lie 5 and 4 px from the edge; after, 303 and 304: 1 and 0.
  CHECK(m.boundary_pixels_before == 2 * kH);
  CHECK(m.occlusion_pixels_before == 2 * kH);
  CHECK(m.occlusion_before == doctest::Approx(4.5));
  CHECK(m.boundary_before == doctest::Approx(4.5));
  CHECK(m.occlusion_pixels_after == 2 * kH);
  CHECK(m.occlusion_after == doctest::Approx(0.5));
  CHECK(m.boundary_after == doctest::Approx(0.5));
  CHECK(m.occlusion_gain() == doctest::Approx(4.0 / 4.5));
  CHECK(m.interior_kept == 1.0);  // every changed pixel is within 4 px of the projected boundary
  CHECK(m.objects == 2);
  CHECK(m.objects_lost == 0);
  CHECK(m.least_kept == doctest::Approx(1.0 - 4.0 / 348.0));
  CHECK(m.chords == 0);
}

TEST_CASE("FR2D-61/62: an object swallowed and a wedge closed by a chord: one object lost, one chord, the interior changed counted") {
  HandMade f;
  // Object 2: an 80 × 80 box inside object 1, 2 m away; the photo shows its outline.
  for (int y = 200; y < 280; ++y)
    for (int x = 400; x < 480; ++x) f.projected[at(x, y)] = 2, f.depth[at(x, y)] = 2.0f;
  for (int x = 400; x < 480; ++x) f.edges.edges[at(x, 200)] = f.edges.edges[at(x, 279)] = 1;
  for (int y = 200; y < 280; ++y) f.edges.edges[at(400, y)] = f.edges.edges[at(479, y)] = 1;
  f.aligned = f.projected;
  for (int y = 200; y < 280; ++y)
    for (int x = 400; x < 480; ++x) f.aligned[at(x, y)] = 1;  // swallowed by the object behind it
  // A wedge of object 0 over object 1 at the top, closed by a diagonal over no edge.
  std::size_t wedge_interior = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 300; x < 340; ++x)
      if ((x - 300) * 60 < 40 * (60 - y)) {
        f.aligned[at(x, y)] = 0;
        wedge_interior += x - 300 > 12;  // its distance to the projected boundary (column 300)
      }
  const auto m = f.measure();
  CHECK(m.objects == 3);
  CHECK(m.objects_lost == 1);
  CHECK(m.least_kept == 0.0);
  CHECK(m.chords == 1);
  // Changed interior: the wedge's pixels beyond 12 px, and the box's inside beyond 12 px of its
  // ring (x, y in 413 … 466 and 213 … 266: 54 × 54).
  const double changed = static_cast<double>(m.interior_pixels) * (1.0 - m.interior_kept);
  CHECK(std::lround(changed) == static_cast<long>(wedge_interior + 54 * 54));
}

TEST_CASE("FR2D-60: the photo's dark border is found, its rim's edge masked, a photo without one keeps every pixel") {
  algo::RgbImage img(200, 150, {160, 150, 140});
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x)
      if (std::min({x, y, 199 - x, 149 - y}) < 4) {
        std::uint8_t* p = img.at(x, y);
        p[0] = p[1] = p[2] = 5;
      }
  for (int y = 50; y < 100; ++y)
    for (int x = 60; x < 120; ++x) img.at(x, y)[0] = img.at(x, y)[1] = img.at(x, y)[2] = 40;  // a dark box
  const auto m = algo::photo_edges(img, {});
  CHECK(m.border.left == 4);
  CHECK(m.border.top == 4);
  CHECK(m.border.right == 4);
  CHECK(m.border.bottom == 4);
  CHECK(m.margin > 0);
  std::size_t rim = 0, box = 0;
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x) {
      const bool near_rim = std::min({x, y, 199 - x, 149 - y}) < 4 + m.margin;
      if (near_rim) rim += m.edges[static_cast<std::size_t>(y * 200 + x)] + (m.is_valid(x, y) ? 1 : 0);
      else box += m.edges[static_cast<std::size_t>(y * 200 + x)];
    }
  CHECK(rim == 0);   // no edge and no valid pixel in the border's mask
  CHECK(box > 150);  // the box's outline is found
  const auto plain = algo::photo_edges(algo::RgbImage(200, 150, {160, 150, 140}), {});
  CHECK(!plain.border.any());
  CHECK(std::count(plain.valid.begin(), plain.valid.end(), 1) == 200 * 150);
}
