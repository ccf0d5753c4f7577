#pragma once
// A textbook O(n³) Hungarian algorithm (Kuhn–Munkres with potentials, as in e-maxx's notes):
// short, well known, independent of LAPJV — the reference the assignment tests compare against
// and the baseline search_bench times it with.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace sm::testing {

// Minimum total cost of a square n × n row-major matrix, and the column of each row.
inline double hungarian_reference(std::span<const double> cost, std::size_t n, std::vector<int>* column_of_row = nullptr) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0);
  std::vector<std::size_t> p(n + 1, 0), way(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(n + 1, inf);
    std::vector<char> used(n + 1, 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= n; ++j)
        if (!used[j]) {
          const double cur = cost[(i0 - 1) * n + (j - 1)] - u[i0] - v[j];
          if (cur < minv[j]) {
            minv[j] = cur;
            way[j] = j0;
          }
          if (minv[j] < delta) {
            delta = minv[j];
            j1 = j;
          }
        }
      for (std::size_t j = 0; j <= n; ++j)
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  double total = 0;
  if (column_of_row) column_of_row->assign(n, -1);
  for (std::size_t j = 1; j <= n; ++j) {
    total += cost[(p[j] - 1) * n + (j - 1)];
    if (column_of_row) (*column_of_row)[p[j] - 1] = static_cast<int>(j - 1);
  }
  return total;
}

}  // namespace sm::testing
