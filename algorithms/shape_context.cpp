#include "algorithms/shape_context.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace sm::algo {
namespace {

// Polar bin from u·n and |u|², uniform in θ ∈ [0, π] with 6 bins, without trigonometry: the
// bin edges are where cos θ = ±√3/2, ±1/2, 0, compared through squares.
int polar_bin6(double along_normal, double length_squared) {
  const double a2 = along_normal * along_normal;
  const int from_pole = a2 > 0.75 * length_squared ? 0 : (a2 > 0.25 * length_squared ? 1 : 2);
  return along_normal >= 0 ? from_pole : 5 - from_pole;
}

// Azimuth bin of (x, y) in six 60° sectors counted anticlockwise from +x: sector edges are where
// |x| = |y|/√3.
int azimuth_bin6(double x, double y) {
  const double edge = std::abs(y) * 0.57735026918962576;
  if (y >= 0) return x > edge ? 0 : (x < -edge ? 2 : 1);
  return x < -edge ? 3 : (x > edge ? 5 : 4);
}

int uniform_bin(double value, double range, int count) {
  return std::clamp(static_cast<int>(value / range * count), 0, count - 1);
}

// A unit vector perpendicular to n, towards `direction` where it is not parallel to n.
Eigen::Vector3d tangent_towards(const Eigen::Vector3d& n, const Eigen::Vector3d& direction) {
  Eigen::Vector3d t = direction - direction.dot(n) * n;
  if (t.squaredNorm() > 1e-18 * std::max(1.0, direction.squaredNorm())) return t.normalized();
  return n.unitOrthogonal();  // the point sits on the centroid's normal line: any tangent will do
}

}  // namespace

ShapeContexts shape_contexts(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals,
                             const ShapeContextBins& bins) {
  ShapeContexts result;
  result.bins = bins.size();
  const std::size_t n = points.size();
  result.values.assign(n * static_cast<std::size_t>(result.bins), 0.0f);
  if (n < 2) return result;

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p.cast<double>();
  centroid /= static_cast<double>(n);

  double distance_sum = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) distance_sum += (points[i] - points[j]).cast<double>().norm();
  const double mean_distance = distance_sum / (0.5 * static_cast<double>(n) * static_cast<double>(n - 1));
  if (!(mean_distance > 0)) return result;  // all points coincide: nothing to describe

  // Squared radial bin edges in absolute units: inner·(outer/inner)^(k/R), k = 1 … R.
  std::vector<double> edge2(static_cast<std::size_t>(bins.radial));
  for (int k = 1; k <= bins.radial; ++k) {
    const double r = bins.inner_radius * std::pow(bins.outer_radius / bins.inner_radius, double(k) / bins.radial);
    edge2[static_cast<std::size_t>(k - 1)] = r * r * mean_distance * mean_distance;
  }
  const bool six_by_six = bins.polar == 6 && bins.azimuth == 6;

  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const Eigen::Vector3d p = points[i].cast<double>();
    const Eigen::Vector3d normal = normals[i].cast<double>().normalized();
    const Eigen::Vector3d tangent = tangent_towards(normal, centroid - p);
    const Eigen::Vector3d binormal = normal.cross(tangent);
    float* histogram = result.values.data() + i * static_cast<std::size_t>(result.bins);
    int counted = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Eigen::Vector3d u = points[j].cast<double>() - p;
      const double length2 = u.squaredNorm();
      const auto radial = static_cast<int>(std::lower_bound(edge2.begin(), edge2.end(), length2) - edge2.begin());
      if (radial >= bins.radial) continue;  // beyond the outer radius
      const double along_normal = u.dot(normal), x = u.dot(tangent), y = u.dot(binormal);
      int polar, azimuth;
      if (six_by_six) {
        polar = polar_bin6(along_normal, length2);
        azimuth = azimuth_bin6(x, y);
      } else {
        const double length = std::sqrt(length2);
        polar = uniform_bin(std::acos(std::clamp(along_normal / length, -1.0, 1.0)), M_PI, bins.polar);
        double phi = std::atan2(y, x);
        if (phi < 0) phi += 2 * M_PI;
        azimuth = uniform_bin(phi, 2 * M_PI, bins.azimuth);
      }
      histogram[(radial * bins.polar + polar) * bins.azimuth + azimuth] += 1.0f;
      ++counted;
    }
    if (counted > 0) {
      const float scale = 1.0f / static_cast<float>(counted);
      for (int b = 0; b < result.bins; ++b) histogram[b] *= scale;
    }
  });
  return result;
}

double chi_squared(std::span<const float> a, std::span<const float> b) {
  // (a − b)² / (a + b) with 0/0 = 0: the tiny term keeps the loop branch-free. Eight independent
  // partial sums let the compiler vectorise it without reassociating floats (-ffast-math).
  constexpr std::size_t kLanes = 8;
  float lanes[kLanes] = {};
  const std::size_t n = a.size();
  std::size_t k = 0;
  for (; k + kLanes <= n; k += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) {
      const float d = a[k + l] - b[k + l];
      lanes[l] += d * d / (a[k + l] + b[k + l] + 1e-30f);
    }
  float sum = 0;
  for (; k < n; ++k) {
    const float d = a[k] - b[k];
    sum += d * d / (a[k] + b[k] + 1e-30f);
  }
  for (const float lane : lanes) sum += lane;
  return 0.5 * static_cast<double>(sum);
}

std::vector<double> chi_squared_costs(const ShapeContexts& a, const ShapeContexts& b) {
  const std::size_t rows = a.count(), cols = b.count();
  std::vector<double> costs(rows * cols);
  tbb::parallel_for(std::size_t{0}, rows, [&](std::size_t i) {
    const auto ha = a.histogram(i);
    for (std::size_t j = 0; j < cols; ++j) costs[i * cols + j] = chi_squared(ha, b.histogram(j));
  });
  return costs;
}

}  // namespace sm::algo
