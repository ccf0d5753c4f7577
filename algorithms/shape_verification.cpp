#include "algorithms/shape_verification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "algorithms/rigid_alignment.hpp"

namespace sm::algo {

namespace {

// Nearest point of `to` for each point of `from` (brute force: shapes hold a few hundred
// points, so this costs less than the assignment that precedes it).
void nearest(std::span<const Eigen::Vector3d> from, std::span<const Eigen::Vector3d> to, std::vector<std::size_t>& index,
             std::vector<double>& distance2) {
  index.assign(from.size(), 0);
  distance2.assign(from.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < from.size(); ++i)
    for (std::size_t j = 0; j < to.size(); ++j)
      if (const double d = (from[i] - to[j]).squaredNorm(); d < distance2[i]) {
        distance2[i] = d;
        index[i] = j;
      }
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The median distance from a point to its nearest other point: the sampling's spacing.
double spacing(std::span<const Eigen::Vector3d> points) {
  std::vector<double> d(points.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < points.size(); ++j)
      if (i != j) d[i] = std::min(d[i], (points[i] - points[j]).squaredNorm());
  return std::sqrt(median(std::move(d)));
}

}  // namespace

Verification verify_alignment(std::span<const Eigen::Vector3f> template_points,
                              std::span<const Eigen::Vector3f> candidate_points, const Eigen::Isometry3d& start,
                              std::span<const Eigen::Vector3f> template_colors,
                              std::span<const Eigen::Vector3f> candidate_colors, const VerificationOptions& options) {
  Verification v;
  v.transform = start;
  if (template_points.size() < 3 || candidate_points.size() < 3) return v;
  std::vector<Eigen::Vector3d> target(template_points.size()), source(candidate_points.size()), moved(candidate_points.size());
  for (std::size_t i = 0; i < target.size(); ++i) target[i] = template_points[i].cast<double>();
  for (std::size_t i = 0; i < source.size(); ++i) source[i] = candidate_points[i].cast<double>();
  v.radius = options.radius_factor * spacing(target);
  const double radius2 = v.radius * v.radius;

  std::vector<std::size_t> index;
  std::vector<double> distance2;
  // Trimmed ICP: pairs farther than a few radii apart are clutter or a missing part, not
  // evidence about the motion. The trimming distance shrinks from coarse to the radius.
  for (int it = 0; it < options.icp_iterations; ++it) {
    for (std::size_t i = 0; i < source.size(); ++i) moved[i] = v.transform * source[i];
    nearest(moved, target, index, distance2);
    const double scale = std::max(1.0, 4.0 * (1.0 - double(it) / std::max(1, options.icp_iterations - 1)));
    const double trim2 = radius2 * scale * scale * 4.0;
    std::vector<Eigen::Vector3d> s, d;
    for (std::size_t i = 0; i < source.size(); ++i)
      if (distance2[i] <= trim2) {
        s.push_back(source[i]);
        d.push_back(target[index[i]]);
      }
    const auto fit = horn_alignment(s, d);
    if (!fit) break;
    v.transform = *fit;
  }

  for (std::size_t i = 0; i < source.size(); ++i) moved[i] = v.transform * source[i];
  nearest(moved, target, index, distance2);
  const bool colors = template_colors.size() == target.size() && candidate_colors.size() == source.size();
  std::size_t near = 0;
  double color_sum = 0;
  for (std::size_t i = 0; i < source.size(); ++i)
    if (distance2[i] <= radius2) {
      ++near;
      if (colors) color_sum += (candidate_colors[i] - template_colors[index[i]]).norm() / (255.0f * std::sqrt(3.0f));
    }
  v.candidate_covered = double(near) / double(source.size());
  v.color_distance = near == 0 ? 0.0 : color_sum / double(near);
  nearest(target, moved, index, distance2);
  v.template_covered =
      double(std::count_if(distance2.begin(), distance2.end(), [&](double d) { return d <= radius2; })) /
      double(target.size());
  return v;
}

}  // namespace sm::algo
