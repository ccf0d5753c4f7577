// Contour alignment of one frame and the projection filters (spec/frames2d.md FR2D-3, FR2D-4,
// FR2D-10 … FR2D-16).
#include <doctest/doctest.h>

#include "algorithms/canny_edges.hpp"
#include "algorithms/contour_alignment.hpp"
#include "algorithms/projection_filters.hpp"

using namespace sm;

namespace {

constexpr int kW = 160, kH = 120;

// A bright box [x0, x1) × [y0, y1) on a dark background, as a colour image.
algo::RgbImage box_image(int x0, int y0, int x1, int y1) {
  algo::RgbImage img(kW, kH, {30, 30, 30});
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = 200, p[1] = 180, p[2] = 160;
    }
  return img;
}

std::vector<std::int32_t> box_labels(int x0, int y0, int x1, int y1) {
  std::vector<std::int32_t> l(static_cast<std::size_t>(kW * kH), 0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) l[static_cast<std::size_t>(y * kW + x)] = 1;
  return l;
}

double iou_of(const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& b, std::int32_t label) {
  std::size_t both = 0, either = 0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    both += a[p] == label && b[p] == label;
    either += a[p] == label || b[p] == label;
  }
  return either ? static_cast<double>(both) / static_cast<double>(either) : 1.0;
}

}  // namespace

TEST_CASE("FR2D-10: alignment moves a misregistered box onto its edges, and keeps the objects disjoint") {
  const auto truth = box_labels(50, 40, 110, 80);
  const auto projected = box_labels(55, 44, 115, 84);  // 5 px right, 4 px down
  const auto edges = algo::canny_edges(box_image(50, 40, 110, 80), {});
  // The paper's method: the k nearest edges within δ, every change kept. (5 px on a 160-px frame
  // is 3 % of it, beyond the reach of the supported-change rules, which keep the projection:
  // checked below.)
  algo::ContourAlignmentOptions o;
  o.search = algo::CandidateSearch::nearest;
  o.keep_supported = false;
  const auto r = algo::align_contours(kW, kH, projected, edges, o);
  REQUIRE(r.labels.size() == truth.size());
  CHECK(algo::align_contours(kW, kH, projected, edges, {}).labels == projected);  // FR2D-21: beyond reach
  CHECK(r.objects == 2);
  const double before = iou_of(projected, truth, 1), after = iou_of(r.labels, truth, 1);
  MESSAGE("box IoU projected ", before, ", aligned ", after);
  CHECK(after > before);
  CHECK(after > 0.93);
  CHECK(iou_of(r.labels, truth, 0) > iou_of(projected, truth, 0));
  for (const auto l : r.labels) CHECK((l == 0 || l == 1));  // one label per pixel, none invented
}

TEST_CASE("FR2D-16: with local shape, continuity and smoothness all off, nothing pulls the contour anywhere in particular") {
  const auto projected = box_labels(55, 44, 115, 84);
  const auto edges = algo::canny_edges(box_image(50, 40, 110, 80), {});
  algo::ContourAlignmentOptions o;  // the paper's method, as in FR2D-10
  o.search = algo::CandidateSearch::nearest;
  o.keep_supported = false;
  o.local_shape = o.continuity = o.smoothness = false;
  const auto all_off = algo::align_contours(kW, kH, projected, edges, o);
  o.local_shape = o.continuity = o.smoothness = true;
  const auto all_on = algo::align_contours(kW, kH, projected, edges, o);
  const auto truth = box_labels(50, 40, 110, 80);
  CHECK(iou_of(all_on.labels, truth, 1) > iou_of(all_off.labels, truth, 1));
  o.candidates = 0;
  CHECK_FALSE(o.validate().empty());
  // Sizes that disagree give the labels back untouched.
  const auto wrong = algo::align_contours(kW, kH, projected, std::vector<std::uint8_t>(10, 0), {});
  CHECK(wrong.labels == projected);
}

TEST_CASE("FR2D-3: pixels whose rendered depth disagrees with the sensor by more than 0.2 m + 1 % are dropped") {
  std::vector<std::int32_t> labels{1, 1, 1, 1};
  const std::vector<float> rendered{2.0f, 2.0f, 2.0f, 2.0f};
  const std::vector<std::uint16_t> sensor{2000, 2215, 2250, 0};  // agree, within 0.22 m, beyond, no reading
  CHECK(algo::drop_depth_disagreement(labels, rendered, sensor, {}) == 1);
  CHECK(labels == std::vector<std::int32_t>{1, 1, -1, 1});
}

TEST_CASE("FR2D-4: the 5×5 agreement filter removes salt noise and keeps boundaries") {
  const int w = 12, h = 10;
  std::vector<std::int32_t> l(static_cast<std::size_t>(w * h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 6; x < w; ++x) l[static_cast<std::size_t>(y * w + x)] = 1;
  l[static_cast<std::size_t>(4 * w + 2)] = 7;  // salt
  l[static_cast<std::size_t>(0)] = -1;         // void stays void
  const auto f = algo::agreement_filter_5x5(w, h, l);
  CHECK(f[static_cast<std::size_t>(4 * w + 2)] == 0);
  CHECK(f[0] == -1);
  for (int y = 0; y < h; ++y) {
    CHECK(f[static_cast<std::size_t>(y * w + 5)] == 0);
    CHECK(f[static_cast<std::size_t>(y * w + 6)] == 1);
  }
}
