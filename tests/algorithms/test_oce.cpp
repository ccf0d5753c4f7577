#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "algorithms/oce.hpp"

using namespace sm::algo;

namespace {
using Labels = std::vector<std::int32_t>;
}  // namespace

TEST_CASE("SEG-30: the OCE of identical partitions is 0, whatever the label values") {
  const Labels g = {0, 0, 1, 1, 1, 7, 7, 3};
  const Labels s = {5, 5, 2, 2, 2, 0, 0, 9};  // the same partition, relabelled
  const auto r = oce(g, s);
  CHECK(r.error.empty());
  CHECK(r.oce == 0.0);
  CHECK(r.error_gs == 0.0);
  CHECK(r.error_sg == 0.0);
  CHECK(r.objects == 4);
  CHECK(r.segments == 4);
}

TEST_CASE("SEG-30: OCE of an object split in two halves and of two objects merged is 1/2") {
  // G = {A = 0..3}, S = {B1 = 0..1, B2 = 2..3}.
  // E(G,S) = 1 − (2/4 · 2/4 + 2/4 · 2/4) = 1/2  (IoU(A, Bi) = 2/4, W = |Bi| / (|B1| + |B2|) = 1/2).
  // E(S,G) = Σ_i [1 − IoU(Bi, A) · 1] · |Bi|/4 = (1 − 1/2)·1/2 + (1 − 1/2)·1/2 = 1/2.
  const Labels g = {0, 0, 0, 0};
  const Labels s = {0, 0, 1, 1};
  auto r = oce(g, s);
  CHECK(r.error_gs == doctest::Approx(0.5));
  CHECK(r.error_sg == doctest::Approx(0.5));
  CHECK(r.oce == doctest::Approx(0.5));
  r = oce(s, g);  // under-segmentation: the same numbers with the roles swapped
  CHECK(r.oce == doctest::Approx(0.5));
}

TEST_CASE("SEG-30: OCE is the smaller of the two directed errors and symmetric in its arguments") {
  // G = {A1 = 0..5 (6), A2 = 6..7 (2)}, S = {B1 = 0..3 (4), B2 = 4..7 (4)}.
  // Cells: |A1∩B1| = 4, |A1∩B2| = 2, |A2∩B2| = 2.
  // E(G,S): A1: 1 − [4/6 · 4/8 + 2/8 · 4/8] = 1 − 11/24 = 13/24, weight 6/8 → 13/32;
  //         A2: 1 − [2/4 · 1] = 1/2, weight 2/8 → 1/8.   E(G,S) = 13/32 + 4/32 = 17/32.
  // E(S,G): B1: 1 − 4/6 · 1 = 1/3, weight 4/8 → 1/6;
  //         B2: 1 − [2/8 · 6/8 + 2/4 · 2/8] = 1 − 5/16 = 11/16, weight 4/8 → 11/32.
  //         E(S,G) = 1/6 + 11/32 = 49/96.   OCE = min(51/96, 49/96) = 49/96.
  const Labels g = {0, 0, 0, 0, 0, 0, 1, 1};
  const Labels s = {0, 0, 0, 0, 1, 1, 1, 1};
  const auto r = oce(g, s);
  CHECK(r.error_gs == doctest::Approx(17.0 / 32.0));
  CHECK(r.error_sg == doctest::Approx(49.0 / 96.0));
  CHECK(r.oce == doctest::Approx(49.0 / 96.0));
  const auto swapped = oce(s, g);
  CHECK(swapped.error_gs == doctest::Approx(49.0 / 96.0));
  CHECK(swapped.error_sg == doctest::Approx(17.0 / 32.0));
  CHECK(swapped.oce == doctest::Approx(r.oce));
}

TEST_CASE("SEG-31: elements with a negative ground-truth or segment label are ignored entirely") {
  const Labels g = {0, 0, 0, 0, 0, 0, 1, 1};
  const Labels s = {0, 0, 0, 0, 1, 1, 1, 1};
  const auto base = oce(g, s);
  Labels g2 = g, s2 = s;
  // Unlabelled ground truth inside B2 and an unlabelled segment element: nothing changes.
  g2.insert(g2.end(), {-1, -1, -1, 0});
  s2.insert(s2.end(), {1, 1, 0, -1});
  const auto r = oce(g2, s2);
  CHECK(r.oce == doctest::Approx(base.oce));
  CHECK(r.error_gs == doctest::Approx(base.error_gs));
  CHECK(r.counted_weight == 8.0);
  // Label 0 is an ordinary object.
  CHECK(oce(Labels{0, 0, 1, 1}, Labels{0, 0, 0, 0}).oce == doctest::Approx(0.5));
  // Nothing counted: 0.
  CHECK(oce(Labels{-1, -1}, Labels{0, 1}).oce == 0.0);
}

TEST_CASE("SEG-32: weights count like repeated elements (vertex area weighting)") {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> label(0, 5), count(0, 3);
  Labels g, s, g_rep, s_rep;
  std::vector<double> w;
  for (int i = 0; i < 300; ++i) {
    const int a = label(rng), b = label(rng) / 2, c = count(rng);
    g.push_back(a);
    s.push_back(b);
    w.push_back(c);
    for (int k = 0; k < c; ++k) {
      g_rep.push_back(a);
      s_rep.push_back(b);
    }
  }
  const auto weighted = oce(g, s, w);
  const auto repeated = oce(g_rep, s_rep);
  CHECK(weighted.oce == doctest::Approx(repeated.oce).epsilon(1e-12));
  CHECK(weighted.error_gs == doctest::Approx(repeated.error_gs).epsilon(1e-12));
  CHECK(weighted.error_sg == doctest::Approx(repeated.error_sg).epsilon(1e-12));
  // Scaling every weight changes nothing.
  for (auto& x : w) x *= 0.37;
  CHECK(oce(g, s, w).oce == doctest::Approx(weighted.oce).epsilon(1e-12));
}

TEST_CASE("SEG-33: OCE reports inputs of different sizes and bad weights as errors") {
  CHECK(!oce(Labels{0, 1}, Labels{0}).error.empty());
  CHECK(!oce(Labels{0, 1}, Labels{0, 1}, std::vector<double>{1.0}).error.empty());
  CHECK(!oce(Labels{0, 1}, Labels{0, 1}, std::vector<double>{1.0, -2.0}).error.empty());
  CHECK(!oce(Labels{0, 1}, Labels{0, 1}, std::vector<double>{1.0, NAN}).error.empty());
  const std::vector<std::uint32_t> ids = {4, 4, 9};
  CHECK(oce(Labels{1, 1, 2}, ids).oce == 0.0);
}

TEST_CASE("SEG-34: boundary tolerance unlabels the vertices within R face rings of a label boundary") {
  // A strip of 6 vertices, 0-1-2-3-4-5 along x, two rows (top row 6 … 11); faces between
  // neighbouring columns. Labels: columns 0–2 object 0, columns 3–5 object 1.
  std::vector<std::array<std::uint32_t, 3>> faces;
  for (std::uint32_t c = 0; c + 1 < 6; ++c) {
    faces.push_back({c, c + 1, c + 7});
    faces.push_back({c, c + 7, c + 6});
  }
  std::vector<std::int32_t> labels(12);
  for (int v = 0; v < 12; ++v) labels[static_cast<std::size_t>(v)] = (v % 6) < 3 ? 0 : 1;
  CHECK(without_label_boundaries(labels, faces, 0) == labels);
  const auto one = without_label_boundaries(labels, faces, 1);
  for (int v = 0; v < 12; ++v) {
    const int column = v % 6;
    CHECK(one[static_cast<std::size_t>(v)] == ((column == 2 || column == 3) ? -1 : labels[static_cast<std::size_t>(v)]));
  }
  const auto two = without_label_boundaries(labels, faces, 2);
  for (int v = 0; v < 12; ++v) {
    const int column = v % 6;
    CHECK(two[static_cast<std::size_t>(v)] == ((column >= 1 && column <= 4) ? -1 : labels[static_cast<std::size_t>(v)]));
  }
  // A one-vertex contact no longer costs the object its whole region: segment 0 takes the
  // boundary column 3 too (a disagreement right at the boundary).
  std::vector<std::int32_t> seg = labels;
  seg[3] = seg[9] = 0;
  CHECK(oce(labels, seg).oce > 0.0);
  CHECK(oce(one, seg).oce == 0.0);
}
