// The contour DP against brute force (spec/frames2d.md FR2D-12).
#include <doctest/doctest.h>

#include <functional>
#include <limits>
#include <random>

#include "algorithms/contour_alignment_dp.hpp"

using namespace sm;

namespace {

algo::ContourDpProblem random_problem(std::mt19937& rng, std::size_t n, float k1, float k2, bool closed) {
  std::uniform_int_distribution<int> count(1, 3);
  std::uniform_real_distribution<float> coord(0.0f, 20.0f), unary(0.0f, 1.0f);
  algo::ContourDpProblem p;
  p.continuity = k1;
  p.smoothness = k2;
  p.closed = closed;
  p.first.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = count(rng);
    for (int j = 0; j < c; ++j) {
      p.x.push_back(coord(rng));
      p.y.push_back(coord(rng));
      p.cost.push_back(unary(rng));
    }
    p.first.push_back(static_cast<std::uint32_t>(p.cost.size()));
  }
  return p;
}

// The minimum of the objective over every choice; `fixed` pins points 0 and 1 when given.
double brute_force(const algo::ContourDpProblem& p, const std::uint32_t* fixed = nullptr, std::size_t start = 0) {
  const std::size_t n = p.points();
  std::vector<std::uint32_t> choice(n);
  double best = std::numeric_limits<double>::infinity();
  std::function<void(std::size_t)> walk = [&](std::size_t i) {
    if (i == n) {
      best = std::min(best, algo::contour_dp_objective(p, choice));
      return;
    }
    for (std::uint32_t c = p.first[i]; c < p.first[i + 1]; ++c) {
      if (fixed && i == start && c != fixed[0]) continue;
      if (fixed && i == (start + 1) % n && c != fixed[1]) continue;
      choice[i] = c;
      walk(i + 1);
    }
  };
  walk(0);
  return best;
}

}  // namespace

TEST_CASE("FR2D-12: the open-contour DP equals brute force on small cases, with every combination of terms") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = 2 + static_cast<std::size_t>(trial % 6);
    const float k1 = trial % 2 ? 0.1f : 0.0f, k2 = (trial / 2) % 2 ? 3.0f : 0.0f;
    const auto p = random_problem(rng, n, k1, k2, false);
    REQUIRE(p.validate().empty());
    const auto r = algo::solve_contour_dp(p);
    CAPTURE(trial);
    CHECK(r.cost == doctest::Approx(brute_force(p)).epsilon(1e-5));
    CHECK(r.cost == doctest::Approx(algo::contour_dp_objective(p, r.choice)));
  }
}

TEST_CASE("FR2D-12: the closed-contour DP is exact given its fixed pair and never worse than the open solution") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 4 + static_cast<std::size_t>(trial % 4);
    const auto p = random_problem(rng, n, 0.1f, 3.0f, true);
    CAPTURE(trial);
    // Exact given the first two choices of a pass started at `start`.
    const std::size_t start = n / 2;
    const std::uint32_t fixed[2] = {p.first[start], p.first[(start + 1) % n + 1] - 1};
    const auto pinned = algo::solve_contour_dp_from(p, start, true, fixed);
    CHECK(pinned.choice[start] == fixed[0]);
    CHECK(pinned.choice[(start + 1) % n] == fixed[1]);
    CHECK(pinned.cost == doctest::Approx(brute_force(p, fixed, start)).epsilon(1e-5));
    // The two-pass solution: no better than the true optimum, no worse than the open pass.
    const auto r = algo::solve_contour_dp(p);
    const auto open = algo::solve_contour_dp_from(p, 0, false, nullptr);
    CHECK(r.cost >= brute_force(p) - 1e-4);
    CHECK(r.cost <= algo::contour_dp_objective(p, open.choice) + 1e-4);
  }
}

TEST_CASE("FR2D-12: with continuity and smoothness off each point takes its cheapest candidate") {
  std::mt19937 rng(3);
  const auto p = random_problem(rng, 9, 0.0f, 0.0f, true);
  const auto r = algo::solve_contour_dp(p);
  for (std::size_t i = 0; i < p.points(); ++i) {
    float best = 2;
    for (std::uint32_t c = p.first[i]; c < p.first[i + 1]; ++c) best = std::min(best, p.cost[c]);
    CHECK(p.cost[r.choice[i]] == best);
  }
  algo::ContourDpProblem bad = p;
  bad.first[3] = bad.first[2];
  CHECK_FALSE(bad.validate().empty());
}
