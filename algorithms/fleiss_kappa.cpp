#include "algorithms/fleiss_kappa.hpp"

#include <vector>

namespace sm::algo {

FleissResult fleiss_kappa(std::span<const std::size_t> counts, std::size_t categories) {
  FleissResult r;
  if (categories == 0 || counts.size() % categories != 0) return r;
  r.items = counts.size() / categories;
  if (r.items == 0) return r;
  std::size_t raters = 0;
  for (std::size_t j = 0; j < categories; ++j) raters += counts[j];
  if (raters < 2) return r;
  std::vector<double> column(categories, 0.0);
  double observed = 0;
  for (std::size_t i = 0; i < r.items; ++i) {
    double squares = 0;
    std::size_t sum = 0;
    for (std::size_t j = 0; j < categories; ++j) {
      const auto n = counts[i * categories + j];
      squares += static_cast<double>(n) * static_cast<double>(n);
      column[j] += static_cast<double>(n);
      sum += n;
    }
    if (sum != raters) return FleissResult{std::nullopt, 0, 0, r.items};  // rows must agree on n
    observed += (squares - static_cast<double>(raters)) / (static_cast<double>(raters) * static_cast<double>(raters - 1));
  }
  r.observed = observed / static_cast<double>(r.items);
  for (const double c : column) {
    const double p = c / (static_cast<double>(r.items) * static_cast<double>(raters));
    r.expected += p * p;
  }
  if (r.expected >= 1.0) return r;
  r.kappa = (r.observed - r.expected) / (1.0 - r.expected);
  return r;
}

}  // namespace sm::algo
