// LAPJV after Jonker & Volgenant, "A shortest augmenting path algorithm for dense and sparse
// linear assignment problems", Computing 38 (1987). Variable names follow the paper: x (column of
// row), y (row of column), v (column duals), d (shortest path lengths), pred (path predecessors).
#include "algorithms/linear_assignment.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

namespace sm::algo {
namespace {

constexpr double kLarge = std::numeric_limits<double>::max();

struct Solver {
  std::size_t n;
  const double* c;  // row-major n × n
  std::vector<int> x, y;
  std::vector<double> v;

  double cost(std::size_t i, std::size_t j) const { return c[i * n + j]; }

  // Column reduction and reduction transfer; returns the free rows.
  std::vector<int> column_reduction() {
    x.assign(n, -1);
    y.assign(n, -1);
    v.assign(n, kLarge);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (cost(i, j) < v[j]) {
          v[j] = cost(i, j);
          y[j] = static_cast<int>(i);
        }
    // A row that is the minimum of several columns keeps only the last of them.
    std::vector<char> unique(n, 1);
    for (std::size_t jj = n; jj-- > 0;) {
      const int i = y[jj];
      if (x[i] < 0) {
        x[i] = static_cast<int>(jj);
      } else {
        unique[i] = 0;
        y[jj] = -1;
      }
    }
    std::vector<int> free_rows;
    for (std::size_t i = 0; i < n; ++i) {
      if (x[i] < 0) {
        free_rows.push_back(static_cast<int>(i));
      } else if (unique[i]) {
        // Reduction transfer: lower the assigned column's dual by the row's second-best slack.
        const std::size_t j = static_cast<std::size_t>(x[i]);
        double min = kLarge;
        for (std::size_t j2 = 0; j2 < n; ++j2)
          if (j2 != j) min = std::min(min, cost(i, j2) - v[j2]);
        v[j] -= min;
      }
    }
    return free_rows;
  }

  // Augmenting row reduction: each free row takes its best column, displacing its owner.
  std::vector<int> augmenting_row_reduction(std::vector<int> free_rows) {
    std::size_t current = 0, kept = 0, rounds = 0;
    const std::size_t count = free_rows.size();
    while (current < count) {
      ++rounds;
      const int free_i = free_rows[current++];
      // The best and second-best reduced costs of the row.
      std::size_t j1 = 0;
      int j2 = -1;
      double u1 = cost(free_i, 0) - v[0], u2 = kLarge;
      for (std::size_t j = 1; j < n; ++j) {
        const double h = cost(free_i, j) - v[j];
        if (h < u2) {
          if (h >= u1) {
            u2 = h;
            j2 = static_cast<int>(j);
          } else {
            u2 = u1;
            u1 = h;
            j2 = static_cast<int>(j1);
            j1 = j;
          }
        }
      }
      int i0 = y[j1];
      const double v1_new = v[j1] - (u2 - u1);
      const bool lowers = v1_new < v[j1];
      if (rounds < current * n) {
        if (lowers) {
          v[j1] = v1_new;
        } else if (i0 >= 0 && j2 >= 0) {
          j1 = static_cast<std::size_t>(j2);
          i0 = y[j1];
        }
        if (i0 >= 0) {
          if (lowers)
            free_rows[--current] = i0;  // the displaced row is tried again at once
          else
            free_rows[kept++] = i0;
        }
      } else if (i0 >= 0) {
        free_rows[kept++] = i0;
      }
      x[free_i] = static_cast<int>(j1);
      y[j1] = free_i;
    }
    free_rows.resize(kept);
    return free_rows;
  }

  // Moves the columns of minimal d in cols[lo..] to the front of that range; returns its end.
  std::size_t find_minimum(std::size_t lo, const std::vector<double>& d, std::vector<int>& cols) const {
    std::size_t hi = lo + 1;
    double mind = d[cols[lo]];
    for (std::size_t k = hi; k < n; ++k) {
      const int j = cols[k];
      if (d[j] <= mind) {
        if (d[j] < mind) {
          hi = lo;
          mind = d[j];
        }
        cols[k] = cols[hi];
        cols[hi++] = j;
      }
    }
    return hi;
  }

  // Scans the rows of the columns in cols[lo, hi); returns a free column reached at minimal
  // distance, or −1.
  int scan(std::size_t& lo, std::size_t& hi, std::vector<double>& d, std::vector<int>& cols, std::vector<int>& pred) const {
    while (lo != hi) {
      int j = cols[lo++];
      const int i = y[j];
      const double mind = d[j];
      const double h = cost(i, j) - v[j] - mind;
      for (std::size_t k = hi; k < n; ++k) {
        j = cols[k];
        const double reduced = cost(i, j) - v[j] - h;
        if (reduced < d[j]) {
          d[j] = reduced;
          pred[j] = i;
          if (reduced == mind) {
            if (y[j] < 0) return j;
            cols[k] = cols[hi];
            cols[hi++] = j;
          }
        }
      }
    }
    return -1;
  }

  // Shortest augmenting path from a free row; updates the duals of the scanned columns.
  int find_path(int start, std::vector<int>& pred) {
    std::vector<int> cols(n);
    std::iota(cols.begin(), cols.end(), 0);
    std::vector<double> d(n);
    for (std::size_t j = 0; j < n; ++j) {
      pred[j] = start;
      d[j] = cost(start, j) - v[j];
    }
    std::size_t lo = 0, hi = 0, ready = 0;
    double level = 0;  // the distance of the columns being scanned
    int final_j = -1;
    while (final_j < 0) {
      if (lo == hi) {
        ready = lo;
        hi = find_minimum(lo, d, cols);
        level = d[cols[lo]];
        for (std::size_t k = lo; k < hi; ++k)
          if (y[cols[k]] < 0) final_j = cols[k];
      }
      if (final_j < 0) final_j = scan(lo, hi, d, cols, pred);
    }
    // The level is kept rather than read back as d[cols[lo]]: when the free column turns up while
    // the last column of the level is scanned, cols[lo] is already a column of a higher level, and
    // the duals would be lowered too far (a suboptimal assignment later; found by the Hungarian
    // comparison test).
    for (std::size_t k = 0; k < ready; ++k) v[cols[k]] += d[cols[k]] - level;
    return final_j;
  }

  void augment(const std::vector<int>& free_rows) {
    std::vector<int> pred(n);
    for (const int free_i : free_rows) {
      int j = find_path(free_i, pred);
      for (int i = -1; i != free_i;) {
        i = pred[j];
        y[j] = i;
        std::swap(j, x[i]);
      }
    }
  }
};

}  // namespace

Assignment solve_assignment(std::span<const double> cost, std::size_t n) {
  Assignment result;
  if (n == 0) return result;
  if (n == 1) {
    result.column_of_row = {0};
    result.cost = cost[0];
    return result;
  }
  Solver solver{n, cost.data(), {}, {}, {}};
  std::vector<int> free_rows = solver.column_reduction();
  for (int round = 0; round < 2 && !free_rows.empty(); ++round)
    free_rows = solver.augmenting_row_reduction(std::move(free_rows));
  if (!free_rows.empty()) solver.augment(free_rows);
  result.column_of_row = std::move(solver.x);
  for (std::size_t i = 0; i < n; ++i) result.cost += cost[i * n + static_cast<std::size_t>(result.column_of_row[i])];
  return result;
}

}  // namespace sm::algo
