#include "algorithms/surface_samples.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <random>

namespace sm::algo {

SurfaceSamples sample_surface(const PositionsView& positions, const FacesView& faces,
                              std::span<const Eigen::Vector3f> vertex_normals, std::size_t count, std::uint64_t seed) {
  SurfaceSamples samples;
  const auto face_count = static_cast<std::size_t>(faces.rows());
  std::vector<double> cumulative(face_count);
  double total = 0;
  for (std::size_t f = 0; f < face_count; ++f) {
    const Eigen::Vector3d a = positions.row(faces(f, 0)).cast<double>().transpose();
    const Eigen::Vector3d b = positions.row(faces(f, 1)).cast<double>().transpose();
    const Eigen::Vector3d c = positions.row(faces(f, 2)).cast<double>().transpose();
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative[f] = total;
  }
  if (!(total > 0) || count == 0) return samples;
  samples.points.reserve(count);
  samples.normals.reserve(count);
  samples.vertex.reserve(count);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const bool interpolate = vertex_normals.size() == static_cast<std::size_t>(positions.rows());
  for (std::size_t k = 0; k < count; ++k) {
    const double at = (static_cast<double>(k) + unit(random)) * total / static_cast<double>(count);
    const auto f = static_cast<std::size_t>(
        std::min<std::ptrdiff_t>(std::upper_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin(),
                                 static_cast<std::ptrdiff_t>(face_count - 1)));
    // Uniform in the triangle: (1 − √r₁, √r₁(1 − r₂), √r₁r₂).
    const double r1 = std::sqrt(unit(random)), r2 = unit(random);
    const double w[3] = {1 - r1, r1 * (1 - r2), r1 * r2};
    const std::uint32_t corner[3] = {faces(f, 0), faces(f, 1), faces(f, 2)};
    Eigen::Vector3f p = Eigen::Vector3f::Zero(), n = Eigen::Vector3f::Zero();
    for (int c = 0; c < 3; ++c) {
      p += static_cast<float>(w[c]) * positions.row(corner[c]).transpose();
      if (interpolate) n += static_cast<float>(w[c]) * vertex_normals[corner[c]];
    }
    const Eigen::Vector3f face_normal = (positions.row(corner[1]) - positions.row(corner[0]))
                                            .cross(positions.row(corner[2]) - positions.row(corner[0]))
                                            .transpose()
                                            .normalized();
    if (!interpolate || n.squaredNorm() < 1e-12f) n = face_normal;
    samples.points.push_back(p);
    samples.normals.push_back(n.normalized());
    samples.vertex.push_back(corner[std::max_element(w, w + 3) - w]);
  }
  return samples;
}

}  // namespace sm::algo
