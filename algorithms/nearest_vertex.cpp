#include "algorithms/nearest_vertex.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <limits>
#include <utility>

namespace sm::algo {

std::vector<std::uint32_t> nearest_vertices(const PositionsView& positions, std::span<const Eigen::Vector3f> queries) {
  const auto n = static_cast<std::size_t>(positions.rows());
  if (n == 0) return {};
  using Best = std::vector<std::pair<float, std::uint32_t>>;  // (squared distance, vertex) per query
  const Best none(queries.size(), {std::numeric_limits<float>::infinity(), 0});
  auto better = [](const std::pair<float, std::uint32_t>& a, const std::pair<float, std::uint32_t>& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  };
  const Best best = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 1 << 15), none,
      [&](const tbb::blocked_range<std::size_t>& r, Best acc) {
        for (std::size_t v = r.begin(); v < r.end(); ++v) {
          const Eigen::Vector3f p = positions.row(static_cast<Eigen::Index>(v)).transpose();
          for (std::size_t q = 0; q < queries.size(); ++q) {
            const std::pair<float, std::uint32_t> candidate{(p - queries[q]).squaredNorm(), static_cast<std::uint32_t>(v)};
            if (better(candidate, acc[q])) acc[q] = candidate;
          }
        }
        return acc;
      },
      [&](Best a, const Best& b) {
        for (std::size_t q = 0; q < a.size(); ++q)
          if (better(b[q], a[q])) a[q] = b[q];
        return a;
      });
  std::vector<std::uint32_t> out(queries.size());
  for (std::size_t q = 0; q < queries.size(); ++q) out[q] = best[q].second;
  return out;
}

}  // namespace sm::algo
