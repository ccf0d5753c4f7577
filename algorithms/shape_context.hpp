#pragma once
// 3D shape context (paper §7.1; Belongie et al. 2002 extended to 3D): at each point of a shape, a
// histogram of where the shape's other points lie — log-spaced distance (normalised by the mean
// pairwise distance, so the descriptor is scale invariant) × polar angle from the point's normal
// × azimuth around the normal measured from the tangent towards the shape's centroid (a local
// frame, so the descriptor is rotation invariant without a global orientation, which incomplete
// scans do not give reliably). spec/search.md SRC-3 … SRC-6.

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace sm::algo {

struct ShapeContextBins {
  int radial = 5, polar = 6, azimuth = 6;
  double inner_radius = 0.125, outer_radius = 2.0;  // × the mean pairwise distance; beyond outer: not counted
  int size() const { return radial * polar * azimuth; }
};

// One histogram per point, `bins.size()` floats each, row-major; each sums to 1 (all zero for a
// point that sees no other point within the outer radius).
struct ShapeContexts {
  int bins = 0;
  std::vector<float> values;  // points × bins
  std::size_t count() const { return bins == 0 ? 0 : values.size() / static_cast<std::size_t>(bins); }
  std::span<const float> histogram(std::size_t i) const {
    return {values.data() + i * static_cast<std::size_t>(bins), static_cast<std::size_t>(bins)};
  }
};

// The descriptors of the shape made of `points` (with unit `normals`, same length).
ShapeContexts shape_contexts(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals,
                             const ShapeContextBins& bins = {});

// χ²(a, b) = ½ Σ (a_b − b_b)² / (a_b + b_b) (eq. 3), in [0, 1] for normalised histograms; the
// cost matrix between every histogram of `a` (rows) and of `b` (columns), row-major.
std::vector<double> chi_squared_costs(const ShapeContexts& a, const ShapeContexts& b);

double chi_squared(std::span<const float> a, std::span<const float> b);

}  // namespace sm::algo
