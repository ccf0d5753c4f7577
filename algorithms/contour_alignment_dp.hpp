#pragma once
// The dynamic programme of contour alignment (paper §8, eq. alignmentdynamicprogramming): along
// an ordered contour u_0 … u_{n−1}, choose for every point one of its candidate edge points f_i
// so as to minimise
//   Σ m_i(f_i) + κ₁ Σ ‖f_i − f_{i−1}‖ + κ₂ Σ cos(f_i − f_{i−1}, f_{i−2} − f_{i−1}).
// The smoothness term spans three points, so the state is the pair (f_{i−1}, f_i): O(n·k³).
// A closed contour adds the terms that wrap around (i = 0 after n − 1). Where two consecutive
// points have one candidate each (on the frame's border) the pair there is forced, and one pass
// started at it is the exact optimum; otherwise an open pass, then a pass started halfway round
// with its first two choices fixed to the open pass's there, exact given that pair
// (spec/frames2d.md FR2D-12).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sm::algo {

struct ContourDpProblem {
  // Candidates of point i are [first[i], first[i + 1]); first has n + 1 entries, each point at
  // least one candidate.
  std::vector<std::uint32_t> first;
  std::vector<float> x, y;  // candidate positions (pixels)
  std::vector<float> cost;  // unary cost m_i of each candidate
  float continuity = 0.1f;  // κ₁ (per pixel)
  float smoothness = 3.0f;  // κ₂
  bool closed = true;

  std::size_t points() const { return first.empty() ? 0 : first.size() - 1; }
  std::string validate() const;  // empty when well formed
};

struct ContourDpResult {
  std::vector<std::uint32_t> choice;  // per point, the index of its chosen candidate (global)
  double cost = 0;                    // the objective of `choice`
};

ContourDpResult solve_contour_dp(const ContourDpProblem& problem);

// The instruction sets the DP's kernels may use: the widest the CPU has (AVX-512, AVX2, chosen
// at run time; the default) or the x86-64 baseline's SSE2. Every set gives the same choices and
// costs bit for bit; the switch lets tests check that on any machine. Process-wide.
enum class ContourDpKernels { widest, baseline };
void set_contour_dp_kernels(ContourDpKernels kernels);

// The objective of a choice (as solve_contour_dp minimises it), for checks and brute force.
double contour_dp_objective(const ContourDpProblem& problem, std::span<const std::uint32_t> choice);

// The DP from point `start` round (or, open, from `start` to start − 1 in cyclic order), with
// the first two choices optionally fixed (global candidate indices; closing terms only with
// them). Exposed for the exactness tests.
ContourDpResult solve_contour_dp_from(const ContourDpProblem& problem, std::size_t start, bool close,
                                      const std::uint32_t* fixed_first_two);

}  // namespace sm::algo
