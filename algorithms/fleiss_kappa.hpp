#pragma once
// Fleiss' κ (Fleiss 1971): agreement of n raters who each put every item in one of k categories,
// beyond what chance would give. spec/merge.md MRG-72.
//   P_i = (Σ_j n_ij² − n) / (n (n − 1)),  P̄ = mean P_i,  p_j = Σ_i n_ij / (N n),  P̄e = Σ_j p_j²,
//   κ = (P̄ − P̄e) / (1 − P̄e).

#include <cstddef>
#include <optional>
#include <span>

namespace sm::algo {

struct FleissResult {
  std::optional<double> kappa;  // none: undefined (no item, fewer than two raters, or P̄e = 1)
  double observed = 0;          // P̄
  double expected = 0;          // P̄e
  std::size_t items = 0;
};

// counts: items × categories, row-major; every row sums to the same number of raters (≥ 2).
// A row with another sum is an error string in the result's place — callers build the table.
FleissResult fleiss_kappa(std::span<const std::size_t> counts, std::size_t categories);

}  // namespace sm::algo
