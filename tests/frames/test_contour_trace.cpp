// Moore-neighbour tracing and the local shape descriptor (spec/frames2d.md FR2D-11, FR2D-13).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "algorithms/contour_trace.hpp"
#include "algorithms/orientation_histogram.hpp"

using namespace sm;

namespace {

bool neighbours(const algo::PixelPoint& a, const algo::PixelPoint& b) {
  return std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1 && !(a == b);
}

// The pixels of `inside` with a 4-neighbour outside (or on the image edge).
std::set<std::pair<int, int>> boundary_pixels(int w, int h, const std::vector<std::uint8_t>& inside) {
  std::set<std::pair<int, int>> out;
  const auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && inside[static_cast<std::size_t>(y * w + x)]; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (in(x, y) && (!in(x - 1, y) || !in(x + 1, y) || !in(x, y - 1) || !in(x, y + 1))) out.insert({x, y});
  return out;
}

}  // namespace

TEST_CASE("FR2D-11: Moore tracing returns an ordered closed contour through every boundary pixel of a disc") {
  const int w = 40, h = 30;
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(w * h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x - 20) * (x - 20) + (y - 14) * (y - 14) <= 100) inside[static_cast<std::size_t>(y * w + x)] = 1;
  const auto contours = algo::trace_outer_contours(w, h, inside);
  REQUIRE(contours.size() == 1);
  const auto& c = contours[0];
  REQUIRE(c.size() > 20);
  for (std::size_t i = 0; i < c.size(); ++i) {
    CAPTURE(i);
    CHECK(neighbours(c[i], c[(i + 1) % c.size()]));  // ordered, and closed: the last meets the first
  }
  std::set<std::pair<int, int>> traced;
  for (const auto& p : c) traced.insert({p.x, p.y});
  CHECK(traced.size() == c.size());  // a convex shape is walked once
  const auto expected = boundary_pixels(w, h, inside);
  for (const auto& p : expected) CHECK(traced.count(p) == 1);
  for (const auto& p : traced) CHECK(inside[static_cast<std::size_t>(p.second * w + p.first)] == 1);
  // Clockwise on screen (y down): the shoelace sum is positive.
  double area2 = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto& a = c[i];
    const auto& b = c[(i + 1) % c.size()];
    area2 += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  CHECK(area2 > 0);
}

TEST_CASE("FR2D-11: a rectangle's contour has its perimeter's length and each component has its own contour") {
  const int w = 30, h = 20;
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(w * h), 0);
  for (int y = 2; y < 9; ++y)
    for (int x = 3; x < 15; ++x) inside[static_cast<std::size_t>(y * w + x)] = 1;  // 12 × 7
  inside[static_cast<std::size_t>(15 * w + 25)] = 1;                                 // a lone pixel
  for (int y = 12; y < 18; ++y) inside[static_cast<std::size_t>(y * w + 5)] = 1;     // a one-pixel-wide line
  const auto all = algo::trace_outer_contours(w, h, inside);
  REQUIRE(all.size() == 3);
  CHECK(all[0].size() == 2 * (12 + 7) - 4);
  CHECK(all[0].front() == algo::PixelPoint{3, 2});
  CHECK(all[1].size() == 10);  // the line, walked down and back up: 6 + 4 pixels
  CHECK(all[2].size() == 1);
  CHECK(algo::trace_outer_contours(w, h, inside, 2).size() == 2);  // the lone pixel is skipped
}

TEST_CASE("FR2D-13: orientation histograms sum to 1 and χ² is 0 for equal, 1 for disjoint histograms") {
  const int w = 41, h = 41;
  std::vector<std::uint8_t> set(static_cast<std::size_t>(w * h), 0);
  for (int x = 0; x < w; ++x) set[static_cast<std::size_t>(20 * w + x)] = 1;  // a horizontal line
  const algo::OrientationHistograms hist(10, 16);
  std::vector<float> a(16), b(16), c(16);
  hist.at(set, w, h, 20, 20, a.data());
  float sum = 0;
  for (float v : a) sum += v;
  CHECK(sum == doctest::Approx(1.0));
  CHECK(a[0] == doctest::Approx(0.5));  // the points to the right: angle 0
  CHECK(a[8] == doctest::Approx(0.5));  // to the left: angle π
  hist.at(set, w, h, 5, 20, b.data());
  CHECK(algo::chi_square(a.data(), b.data(), 16) < 0.2f);  // the same straight line, nearer the edge
  std::vector<std::uint8_t> vertical(static_cast<std::size_t>(w * h), 0);
  for (int y = 0; y < h; ++y) vertical[static_cast<std::size_t>(y * w + 20)] = 1;
  hist.at(vertical, w, h, 20, 20, c.data());
  CHECK(algo::chi_square(a.data(), a.data(), 16) == doctest::Approx(0.0));
  CHECK(algo::chi_square(a.data(), c.data(), 16) == doctest::Approx(1.0));
  std::vector<float> empty(16, 0.0f);
  CHECK(algo::chi_square(a.data(), empty.data(), 16) == doctest::Approx(1.0));
}

TEST_CASE("FR2D-13: the histogram equals a count over every offset of the window, inside and at the border") {
  // Random sparse and dense sets, windows narrower and wider than the sixteen pixels tested at once.
  std::mt19937 rng(13);
  for (const int half : {3, 10, 20})
    for (const double density : {0.05, 0.5}) {
      const int w = 53, h = 37;
      std::bernoulli_distribution point(density);
      std::vector<std::uint8_t> set(static_cast<std::size_t>(w * h));
      for (auto& v : set) v = point(rng) ? 1 : 0;
      const algo::OrientationHistograms hist(half, 16);
      std::vector<float> got(16);
      for (const auto& where : {std::pair{0, 0}, {w - 1, h - 1}, {26, 18}, {2, 30}, {50, 1}, {half, half}}) {
        const int x = where.first, y = where.second;
        CAPTURE(half);
        CAPTURE(x);
        CAPTURE(y);
        std::vector<int> count(16, 0);
        int total = 0;
        for (int dy = -half; dy <= half; ++dy)
          for (int dx = -half; dx <= half; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h || !set[static_cast<std::size_t>(qy * w + qx)]) continue;
            double angle = std::atan2(static_cast<double>(dy), static_cast<double>(dx));
            if (angle < 0) angle += 2 * std::numbers::pi;
            ++count[static_cast<std::size_t>(std::min(15, static_cast<int>(angle / (2 * std::numbers::pi) * 16)))];
            ++total;
          }
        hist.at(set, w, h, x, y, got.data());
        for (int b = 0; b < 16; ++b)
          CHECK(got[static_cast<std::size_t>(b)] == (total ? static_cast<float>(count[static_cast<std::size_t>(b)]) * (1.0f / static_cast<float>(total)) : 0.0f));
      }
    }
}

TEST_CASE("FR2D-11: every contour of a large irregular region is walked once, not around and around") {
  // A wall-like region: the frame minus a few objects, some touching the border.
  const int w = 200, h = 150;
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(w * h), 1);
  const auto cut = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) inside[static_cast<std::size_t>(y * w + x)] = 0;
  };
  cut(20, 100, 60, 150);   // touches the bottom
  cut(80, 30, 120, 70);    // a hole: not part of the outer contour
  cut(150, 0, 200, 40);    // the top right corner
  for (int x = 0; x < w; x += 7) cut(x, 60, x + 3, 62);  // slits along a row
  const auto contours = algo::trace_outer_contours(w, h, inside);
  REQUIRE(!contours.empty());
  std::size_t total = 0;
  for (const auto& c : contours) {
    total += c.size();
    for (std::size_t i = 0; i < c.size(); ++i) CHECK(neighbours(c[i], c[(i + 1) % c.size()]));
  }
  // No more points than boundary pixels (+ the pixels of one-pixel necks, walked twice).
  CHECK(total <= 2 * boundary_pixels(w, h, inside).size());
}
