// The pieces of object search (paper §7): assignment, shape context, rigid alignment, matching,
// sampling (spec/search.md SRC-1 … SRC-11).
#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <numeric>
#include <random>

#include "algorithms/linear_assignment.hpp"
#include "algorithms/principal_frame.hpp"
#include "algorithms/rigid_alignment.hpp"
#include "algorithms/shape_context.hpp"
#include "algorithms/shape_match.hpp"
#include "algorithms/shape_verification.hpp"
#include "algorithms/surface_samples.hpp"
#include "tests/support/hungarian_reference.hpp"

using namespace sm;

namespace {

double brute_force_assignment(const std::vector<double>& cost, std::size_t n) {
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double total = 0;
    for (std::size_t i = 0; i < n; ++i) total += cost[i * n + static_cast<std::size_t>(perm[i])];
    best = std::min(best, total);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

bool is_permutation_of_n(const std::vector<int>& x, std::size_t n) {
  std::vector<int> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i)
    if (sorted[i] != static_cast<int>(i)) return false;
  return sorted.size() == n;
}

// Points on a chair-like shape: a seat, a back and four legs, with outward-ish normals, and 1 mm
// of noise as a scan has (exactly coplanar points would sit on each other's polar bin edge).
void chair_points(std::vector<Eigen::Vector3f>& points, std::vector<Eigen::Vector3f>& normals, std::uint64_t seed,
                  std::size_t count) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<float> u(0, 1);
  std::normal_distribution<float> noise(0, 0.001f);
  for (std::size_t k = 0; k < count; ++k) {
    const float part = u(random);
    if (part < 0.4f) {  // seat
      points.emplace_back(0.45f * u(random), 0.45f * u(random), 0.45f);
      normals.emplace_back(0, 0, 1);
    } else if (part < 0.8f) {  // back
      points.emplace_back(0.45f * u(random), 0.45f, 0.45f + 0.45f * u(random));
      normals.emplace_back(0, -1, 0);
    } else {  // legs
      const int leg = static_cast<int>(u(random) * 4) % 4;
      const float angle = 6.2831853f * u(random);
      points.emplace_back((leg % 2) * 0.42f + 0.02f * std::cos(angle), (leg / 2) * 0.42f + 0.02f * std::sin(angle),
                          0.45f * u(random));
      normals.emplace_back(std::cos(angle), std::sin(angle), 0);
    }
    points.back() += Eigen::Vector3f(noise(random), noise(random), noise(random));
  }
}

}  // namespace

TEST_CASE("SRC-9 assignment equals brute force on small matrices") {
  std::mt19937_64 random(7);
  for (std::size_t n = 1; n <= 7; ++n)
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<double> cost(n * n);
      // Integer costs from a small range make many ties, the hard case for LAPJV's reductions.
      std::uniform_int_distribution<int> small(0, trial % 2 ? 3 : 1000);
      for (auto& c : cost) c = small(random);
      const auto a = algo::solve_assignment(cost, n);
      CAPTURE(n);
      CAPTURE(trial);
      REQUIRE(is_permutation_of_n(a.column_of_row, n));
      CHECK(a.cost == doctest::Approx(brute_force_assignment(cost, n)));
    }
}

TEST_CASE("SRC-9 assignment equals the Hungarian reference on larger matrices") {
  std::mt19937_64 random(11);
  for (const std::size_t n : {20u, 64u, 200u}) {
    std::vector<double> cost(n * n);
    std::uniform_real_distribution<double> unit(0, 1);
    for (auto& c : cost) c = unit(random);
    // A dummy block as shape matching makes it: constant costs in the last quarter of columns.
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 3 * n / 4; j < n; ++j) cost[i * n + j] = 0.5;
    const auto a = algo::solve_assignment(cost, n);
    REQUIRE(is_permutation_of_n(a.column_of_row, n));
    CHECK(a.cost == doctest::Approx(testing::hungarian_reference(cost, n)).epsilon(1e-9));
  }
  CHECK(algo::solve_assignment({}, 0).column_of_row.empty());
}

TEST_CASE("SRC-10 Horn's closed form recovers a rigid motion") {
  const Eigen::Isometry3d truth = Eigen::Translation3d(0.3, -1.2, 2.0) * Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized());
  std::vector<Eigen::Vector3d> source, target;
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int i = 0; i < 20; ++i) {
    source.emplace_back(unit(random), unit(random), unit(random));
    target.push_back(truth * source.back());
  }
  const auto fit = algo::horn_alignment(source, target);
  REQUIRE(fit);
  CHECK((fit->matrix() - truth.matrix()).norm() < 1e-9);
  // Collinear points leave the rotation about their line open: no answer rather than a guess.
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  CHECK_FALSE(algo::horn_alignment(line, line));
  CHECK_FALSE(algo::horn_alignment(std::span(source).first(2), std::span(target).first(2)));

  // RANSAC sees through a third of wrong pairs.
  for (std::size_t i = 0; i < source.size(); i += 3) target[i] += Eigen::Vector3d(0.5, -0.7, 0.4);
  const auto robust = algo::ransac_alignment(source, target, {200, 0.01, 5});
  REQUIRE(robust.found);
  CHECK(robust.inliers == 13);
  CHECK((robust.transform.matrix() - truth.matrix()).norm() < 1e-9);
}

TEST_CASE("SRC-4 shape contexts are normalised and invariant to rotation, translation and scale") {
  std::vector<Eigen::Vector3f> points, normals;
  chair_points(points, normals, 1, 150);
  const auto a = algo::shape_contexts(points, normals);
  REQUIRE(a.count() == 150);
  for (std::size_t i = 0; i < a.count(); ++i) {
    const auto h = a.histogram(i);
    CHECK(std::accumulate(h.begin(), h.end(), 0.0) == doctest::Approx(1.0).epsilon(1e-5));
  }
  const Eigen::Matrix3f rotation = Eigen::AngleAxisf(0.7f, Eigen::Vector3f(0.2f, -1, 0.4f).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3f> moved, turned;
  for (std::size_t i = 0; i < points.size(); ++i) {
    moved.push_back(2.5f * (rotation * points[i]) + Eigen::Vector3f(3, -4, 1));
    turned.push_back(rotation * normals[i]);
  }
  const auto b = algo::shape_contexts(moved, turned);
  // Only points on a bin edge, or near the centroid's normal line (where the tangent towards the
  // centroid turns fast), may change bins.
  std::vector<double> change;
  for (std::size_t i = 0; i < a.count(); ++i) change.push_back(algo::chi_squared(a.histogram(i), b.histogram(i)));
  std::sort(change.begin(), change.end());
  CHECK(change[change.size() / 2] < 1e-6);
  CHECK(change[change.size() * 9 / 10] < 0.02);
  // χ² of normalised histograms lies in [0, 1].
  const auto costs = algo::chi_squared_costs(a, b);
  CHECK(*std::min_element(costs.begin(), costs.end()) >= 0.0);
  CHECK(*std::max_element(costs.begin(), costs.end()) <= 1.0 + 1e-6);
}

TEST_CASE("SRC-8 a moved copy matches with C and E near zero, another shape does not") {
  std::vector<Eigen::Vector3f> points, normals;
  chair_points(points, normals, 2, 150);
  const auto shape = algo::describe_shape(points, normals);
  const Eigen::Isometry3f motion = Eigen::Translation3f(2, 1, 0) * Eigen::AngleAxisf(2.0f, Eigen::Vector3f::UnitZ());
  std::vector<Eigen::Vector3f> moved, turned;
  for (std::size_t i = 0; i < points.size(); ++i) {
    moved.push_back(motion * points[i]);
    turned.push_back(motion.linear() * normals[i]);
  }
  const auto copy = algo::describe_shape(moved, turned);
  const auto same = algo::match_shapes(shape, copy);
  CHECK(same.cost < 0.1);
  CHECK(algo::alignment_error(shape, copy, same) < 0.02);

  // A flat square board of the same size is no chair.
  std::vector<Eigen::Vector3f> board, up;
  std::mt19937_64 random(4);
  std::uniform_real_distribution<float> u(0, 0.9f);
  for (int i = 0; i < 150; ++i) {
    board.emplace_back(u(random), u(random), 0.0f);
    up.emplace_back(0, 0, 1);
  }
  const auto other = algo::match_shapes(shape, algo::describe_shape(board, up));
  CHECK(other.cost > same.cost + 0.2);

  // Sizes differ: C counts the unmatched points at the dummy cost.
  const auto half = algo::describe_shape(std::vector(moved.begin(), moved.begin() + 75),
                                         std::vector(turned.begin(), turned.begin() + 75));
  const auto partial = algo::match_shapes(shape, half);
  CHECK(partial.pairs.size() == 75);
  CHECK(partial.cost >= algo::cost_lower_bound(150, 75, {}) - 1e-12);
  CHECK(algo::cost_lower_bound(150, 75, {}) == doctest::Approx(0.5 * algo::MatchOptions{}.dummy_cost));
}

TEST_CASE("SRC-47 verification: a moved copy lies on the template after ICP, a board or a bigger chair does not") {
  std::vector<Eigen::Vector3f> points, normals;
  chair_points(points, normals, 2, 300);
  const Eigen::Isometry3f motion = Eigen::Translation3f(2, 1, 0) * Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitZ());
  // Another scan of the same chair: other samples, moved.
  std::vector<Eigen::Vector3f> other_points, other_normals;
  chair_points(other_points, other_normals, 9, 300);
  std::vector<Eigen::Vector3f> moved;
  for (const auto& p : other_points) moved.push_back(motion * p);
  // RANSAC's fit is rough: start ICP 4 cm and a few degrees off the true inverse motion.
  const Eigen::Isometry3d rough = Eigen::Translation3d(0.04, -0.03, 0.02) *
                                  Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitZ()) * motion.inverse().cast<double>();
  const auto copy = algo::verify_alignment(points, moved, rough);
  CHECK(copy.radius > 0.01);
  CHECK(copy.radius < 0.1);
  CHECK(copy.overlap() > 0.85);
  CHECK((copy.transform * moved[0].cast<double>() - other_points[0].cast<double>()).norm() < 0.02);

  // A flat board of the chair's footprint: ICP lays it on the seat, but most of the chair is off it.
  std::vector<Eigen::Vector3f> board;
  std::mt19937_64 random(4);
  std::uniform_real_distribution<float> u(0, 0.45f);
  for (int i = 0; i < 300; ++i) board.emplace_back(u(random), u(random), 0.45f);
  const auto flat = algo::verify_alignment(points, board, Eigen::Isometry3d::Identity());
  CHECK(flat.template_covered < 0.6);
  CHECK(flat.overlap() < copy.overlap() - 0.3);

  // Colours: the same chair in another colour is far in colour, the same colour is near.
  const std::vector<Eigen::Vector3f> red(300, Eigen::Vector3f(200, 30, 30)), blue(300, Eigen::Vector3f(30, 30, 200));
  CHECK(algo::verify_alignment(points, moved, rough, red, red).color_distance < 0.01);
  CHECK(algo::verify_alignment(points, moved, rough, red, blue).color_distance > 0.5);
}

TEST_CASE("SRC-1 surface samples are uniform over the area, on the surface, deterministic") {
  // Two squares side by side, one four times the area of the other.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> positions(8, 3);
  positions << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,  //
      2, 0, 0, 4, 0, 0, 4, 2, 0, 2, 2, 0;
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> faces(4, 3);
  faces << 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7;
  const auto a = algo::sample_surface(positions, faces, {}, 5000, 9);
  REQUIRE(a.points.size() == 5000);
  std::size_t in_big = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    CHECK(a.points[i].z() == 0.0f);
    CHECK(a.normals[i].isApprox(Eigen::Vector3f::UnitZ()));
    if (a.points[i].x() >= 2) {
      ++in_big;
      CHECK(a.vertex[i] >= 4);
    }
  }
  CHECK(in_big == 4000);  // stratified: exactly in proportion to area
  const auto b = algo::sample_surface(positions, faces, {}, 5000, 9);
  CHECK(a.points == b.points);
}

TEST_CASE("SRC-14 the principal frame moves with the points") {
  std::vector<Eigen::Vector3f> points, normals;
  chair_points(points, normals, 5, 500);
  for (auto& p : points) p = Eigen::Vector3f(3 * p.x(), p.y(), 0.5f * p.z());  // distinct variances
  const Eigen::Isometry3f motion = Eigen::Translation3f(5, -2, 1) * Eigen::AngleAxisf(0.9f, Eigen::Vector3f(1, 1, 0).normalized());
  std::vector<Eigen::Vector3f> moved;
  for (const auto& p : points) moved.push_back(motion * p);
  const Eigen::Isometry3d f = algo::principal_frame(points), g = algo::principal_frame(moved);
  for (std::size_t i = 0; i < points.size(); i += 50)
    CHECK(((f * points[i].cast<double>()) - (g * moved[i].cast<double>())).norm() < 1e-4);
}
