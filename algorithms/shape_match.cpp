#include "algorithms/shape_match.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "algorithms/linear_assignment.hpp"

namespace sm::algo {

DescribedShape describe_shape(std::vector<Eigen::Vector3f> points, std::vector<Eigen::Vector3f> normals,
                              const ShapeContextBins& bins) {
  DescribedShape shape{std::move(points), std::move(normals), {}};
  shape.contexts = shape_contexts(shape.points, shape.normals, bins);
  return shape;
}

double cost_lower_bound(std::size_t template_points, std::size_t candidate_points, const MatchOptions& options) {
  const std::size_t larger = std::max(template_points, candidate_points);
  if (larger == 0) return std::numeric_limits<double>::infinity();
  const std::size_t unmatched = larger - std::min(template_points, candidate_points);
  return options.dummy_cost * static_cast<double>(unmatched) / static_cast<double>(larger);
}

ShapeMatch match_shapes(const DescribedShape& shape_template, const DescribedShape& candidate,
                        const MatchOptions& options) {
  ShapeMatch match;
  const std::size_t nt = shape_template.points.size(), nc = candidate.points.size();
  match.template_points = nt;
  match.candidate_points = nc;
  if (nt == 0 || nc == 0) {
    match.cost = std::numeric_limits<double>::infinity();
    return match;
  }
  // Square matrix: template points are rows, candidate points columns; the smaller side is
  // padded with dummies at `dummy_cost` (SRC-8).
  const std::size_t n = std::max(nt, nc);
  const std::vector<double> chi2 = chi_squared_costs(shape_template.contexts, candidate.contexts);
  std::vector<double> costs(n * n, options.dummy_cost);
  for (std::size_t i = 0; i < nt; ++i)
    std::copy_n(chi2.begin() + static_cast<std::ptrdiff_t>(i * nc), nc, costs.begin() + static_cast<std::ptrdiff_t>(i * n));
  const Assignment assignment = solve_assignment(costs, n);
  match.cost = assignment.cost / static_cast<double>(n);
  for (std::size_t i = 0; i < nt; ++i) {
    const auto j = static_cast<std::size_t>(assignment.column_of_row[i]);
    if (j < nc) match.pairs.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  }
  return match;
}

double alignment_error(const DescribedShape& shape_template, const DescribedShape& candidate, const ShapeMatch& match,
                       const MatchOptions& options) {
  return align_shapes(shape_template, candidate, match, options).error;
}

ShapeAlignment align_shapes(const DescribedShape& shape_template, const DescribedShape& candidate, const ShapeMatch& match,
                            const MatchOptions& options) {
  ShapeAlignment result;
  std::vector<Eigen::Vector3d> source, target;  // candidate → template
  source.reserve(match.pairs.size());
  target.reserve(match.pairs.size());
  for (const auto& [t, c] : match.pairs) {
    source.push_back(candidate.points[c].cast<double>());
    target.push_back(shape_template.points[t].cast<double>());
  }
  const RansacAlignment fit = ransac_alignment(source, target, options.ransac);
  result.error = std::numeric_limits<double>::infinity();
  if (!fit.found) return result;
  result.found = true;
  result.transform = fit.transform;
  // Eq. 5 over the assignment's pairs: the smaller shape has every point matched; each point of
  // the larger beyond the smaller's count has no π and costs Δ².
  double residual = 0;
  for (std::size_t i = 0; i < source.size(); ++i) residual += (target[i] - fit.transform * source[i]).squaredNorm();
  const double delta2 = options.unmatched_distance * options.unmatched_distance;
  const auto rms = [&](std::size_t points) {
    const double unmatched = static_cast<double>(points - match.pairs.size());
    return std::sqrt((residual + unmatched * delta2) / static_cast<double>(points));
  };
  result.error = std::min(rms(match.template_points), rms(match.candidate_points));
  return result;
}

}  // namespace sm::algo
