#pragma once
// Dense square linear assignment (paper §7.2: the shortest augmenting path algorithm of Jonker
// and Volgenant 1987). Shape matching calls it for every candidate object a search examines, so
// it is the classic LAPJV in full: column reduction with reduction transfer, two rounds of
// augmenting row reduction, then shortest augmenting paths (Dijkstra over reduced costs) for the
// rows still free. O(n³) worst case, far less on the χ² matrices of shape contexts.

#include <cstddef>
#include <span>
#include <vector>

namespace sm::algo {

struct Assignment {
  std::vector<int> column_of_row;  // n entries, a permutation of 0..n−1
  double cost = 0.0;               // Σ cost(i, column_of_row[i])
};

// `cost` is n × n, row-major, finite. n = 0 gives an empty assignment.
Assignment solve_assignment(std::span<const double> cost, std::size_t n);

}  // namespace sm::algo
