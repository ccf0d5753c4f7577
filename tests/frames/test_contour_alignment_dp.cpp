// The contour DP against brute force (spec/frames2d.md FR2D-12).
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "algorithms/contour_alignment_dp.hpp"

using namespace sm;

namespace {

// A problem with its terms' weights and no points yet.
algo::ContourDpProblem no_points(float k1, float k2, bool closed) {
  algo::ContourDpProblem p;
  p.continuity = k1;
  p.smoothness = k2;
  p.closed = closed;
  p.first.push_back(0);
  return p;
}

algo::ContourDpProblem random_problem(std::mt19937& rng, std::size_t n, float k1, float k2, bool closed) {
  std::uniform_int_distribution<int> count(1, 3);
  std::uniform_real_distribution<float> coord(0.0f, 20.0f), unary(0.0f, 1.0f);
  algo::ContourDpProblem p = no_points(k1, k2, closed);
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

// The plain O(n·k³) DP over pair states in double precision, no pruning, no vector lanes: the
// recurrence as FR2D-12 states it, to check the fast solver's exact tricks (FR2D-19) against on
// problems too large for brute force. Visits points start, start + 1, … cyclically; with `fixed`
// the first two are pinned and, when `close`, the closing terms are added.
double reference_dp(const algo::ContourDpProblem& p, std::size_t start, bool close, const std::uint32_t* fixed) {
  const std::size_t n = p.points();
  const auto pt = [&](std::size_t j) { return (start + j) % n; };
  const auto dist = [&](std::uint32_t a, std::uint32_t b) { return std::hypot(double{p.x[a]} - p.x[b], double{p.y[a]} - p.y[b]); };
  const auto turn = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const double ux = double{p.x[c]} - p.x[b], uy = double{p.y[c]} - p.y[b], vx = double{p.x[a]} - p.x[b], vy = double{p.y[a]} - p.y[b];
    const double l = std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
    return l > 0 ? (ux * vx + uy * vy) / l : 0.0;
  };
  const double inf = std::numeric_limits<double>::infinity();
  // cost[(a, b)] over the candidates of points j − 1, j, as a map from global index pairs.
  std::vector<std::vector<double>> layer;  // [b local][c local]
  const auto cands = [&](std::size_t j) {
    std::vector<std::uint32_t> c;
    for (std::uint32_t g = p.first[pt(j)]; g < p.first[pt(j) + 1]; ++g) c.push_back(g);
    return c;
  };
  auto prev = cands(0), cur = cands(1);
  layer.assign(prev.size(), std::vector<double>(cur.size(), inf));
  for (std::size_t a = 0; a < prev.size(); ++a)
    for (std::size_t b = 0; b < cur.size(); ++b) {
      if (fixed && (prev[a] != fixed[0] || cur[b] != fixed[1])) continue;
      layer[a][b] = p.cost[prev[a]] + p.cost[cur[b]] + p.continuity * dist(prev[a], cur[b]);
    }
  for (std::size_t j = 2; j < n; ++j) {
    const auto next = cands(j);
    std::vector<std::vector<double>> out(cur.size(), std::vector<double>(next.size(), inf));
    for (std::size_t b = 0; b < cur.size(); ++b)
      for (std::size_t c = 0; c < next.size(); ++c)
        for (std::size_t a = 0; a < prev.size(); ++a)
          out[b][c] = std::min(out[b][c], layer[a][b] + p.cost[next[c]] + p.continuity * dist(cur[b], next[c]) +
                                              p.smoothness * turn(prev[a], cur[b], next[c]));
    layer = std::move(out);
    prev = cur;
    cur = next;
  }
  double best = inf;
  for (std::size_t b = 0; b < prev.size(); ++b)
    for (std::size_t c = 0; c < cur.size(); ++c) {
      double v = layer[b][c];
      if (close && fixed && n >= 4)
        v += p.continuity * dist(cur[c], fixed[0]) + p.smoothness * turn(prev[b], cur[c], fixed[0]) +
             p.smoothness * turn(cur[c], fixed[0], fixed[1]);
      best = std::min(best, v);
    }
  return best;
}

// Candidates as alignment makes them: the k nearest of a field of edge points around each point
// of a noisy circle, with χ²-like unary costs.
algo::ContourDpProblem alignment_like_problem(std::mt19937& rng, std::size_t n, std::size_t k, float k1, float k2, bool closed) {
  std::uniform_real_distribution<float> jitter(-6.0f, 6.0f), unary(0.0f, 1.0f);
  algo::ContourDpProblem p = no_points(k1, k2, closed);
  for (std::size_t i = 0; i < n; ++i) {
    const double angle = 2 * 3.14159265358979 * static_cast<double>(i) / static_cast<double>(n);
    const float cx = 40 + 30 * static_cast<float>(std::cos(angle)), cy = 40 + 30 * static_cast<float>(std::sin(angle));
    for (std::size_t j = 0; j < k; ++j) {
      // Integer pixel positions, as edge pixels are, so that repeated and collinear points occur.
      p.x.push_back(std::round(cx + jitter(rng)));
      p.y.push_back(std::round(cy + jitter(rng)));
      p.cost.push_back(unary(rng));
    }
    p.first.push_back(static_cast<std::uint32_t>(p.cost.size()));
  }
  return p;
}

}  // namespace

TEST_CASE("FR2D-19: the fast DP step equals the plain O(n·k³) recurrence on alignment-sized problems, with every kernel set") {
  for (const auto kernels : {algo::ContourDpKernels::widest, algo::ContourDpKernels::baseline}) {
    CAPTURE(kernels == algo::ContourDpKernels::widest);
    std::mt19937 rng(19);
    for (int trial = 0; trial < 24; ++trial) {
      const std::size_t n = 12 + static_cast<std::size_t>(trial) * 3, k = 1 + static_cast<std::size_t>(trial * 7 % 30);
      const float k1 = trial % 3 == 0 ? 0.0f : 0.1f, k2 = trial % 4 == 1 ? 0.0f : 3.0f;
      const auto p = alignment_like_problem(rng, n, k, k1, k2, true);
      REQUIRE(p.validate().empty());
      CAPTURE(trial);
      auto as_open = p;
      as_open.closed = false;  // so that the result's cost is the open objective
      algo::set_contour_dp_kernels(kernels);
      const auto open = algo::solve_contour_dp_from(as_open, 0, false, nullptr);
      CHECK(open.cost == doctest::Approx(reference_dp(p, 0, false, nullptr)).epsilon(1e-5));
      const std::size_t start = n / 2;
      const std::uint32_t fixed[2] = {open.choice[start], open.choice[(start + 1) % n]};
      const auto pinned = algo::solve_contour_dp_from(p, start, true, fixed);
      CHECK(pinned.cost == doctest::Approx(reference_dp(p, start, true, fixed)).epsilon(1e-5));
      // The kernel sets agree bit for bit, choices and costs.
      const auto whole = algo::solve_contour_dp(p);
      algo::set_contour_dp_kernels(kernels == algo::ContourDpKernels::widest ? algo::ContourDpKernels::baseline
                                                                              : algo::ContourDpKernels::widest);
      const auto other = algo::solve_contour_dp(p);
      CHECK(whole.choice == other.choice);
      CHECK(whole.cost == other.cost);
    }
  }
  algo::set_contour_dp_kernels(algo::ContourDpKernels::widest);
}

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

TEST_CASE("FR2D-12: two consecutive points of one candidate force the pair there: the closed DP is the exact optimum") {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 4 + static_cast<std::size_t>(trial % 5);
    auto p = random_problem(rng, n, 0.1f, 3.0f, true);
    // Points i and i + 1 (cyclically) keep only their first candidate, as on the frame's border.
    const std::size_t i = static_cast<std::size_t>(trial) % n, next = (i + 1) % n;
    algo::ContourDpProblem forced = no_points(p.continuity, p.smoothness, true);
    for (std::size_t q = 0; q < n; ++q) {
      const std::uint32_t end = q == i || q == next ? p.first[q] + 1 : p.first[q + 1];
      for (std::uint32_t c = p.first[q]; c < end; ++c) {
        forced.x.push_back(p.x[c]);
        forced.y.push_back(p.y[c]);
        forced.cost.push_back(p.cost[c]);
      }
      forced.first.push_back(static_cast<std::uint32_t>(forced.cost.size()));
    }
    CAPTURE(trial);
    const auto r = algo::solve_contour_dp(forced);
    CHECK(r.cost == doctest::Approx(brute_force(forced)).epsilon(1e-5));
    CHECK(r.cost == doctest::Approx(algo::contour_dp_objective(forced, r.choice)));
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
