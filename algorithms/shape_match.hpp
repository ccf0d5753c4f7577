#pragma once
// Matching a candidate shape against a template (paper §7.2): the deformation cost C from an
// optimal assignment of shape contexts with dummy points, and the alignment error E after a
// RANSAC rigid fit of the matched pairs. spec/search.md SRC-7 … SRC-11.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/rigid_alignment.hpp"
#include "algorithms/shape_context.hpp"

namespace sm::algo {

// A point set with its descriptors.
struct DescribedShape {
  std::vector<Eigen::Vector3f> points, normals;
  ShapeContexts contexts;
};
DescribedShape describe_shape(std::vector<Eigen::Vector3f> points, std::vector<Eigen::Vector3f> normals,
                              const ShapeContextBins& bins = {});

struct MatchOptions {
  // Cost of leaving a point unmatched (matched to a dummy). χ² of normalised histograms lies in
  // [0, 1]; 2 makes an unmatched point twice as bad as the worst pair, so a difference in size is
  // evidence against a match: C < 0.7 needs the smaller shape to have 65 % of the larger's points
  // (SRC-8, measured in spec/search.md).
  double dummy_cost = 2.0;
  double unmatched_distance = 2.0;  // Δ of eq. 5, metres
  RansacOptions ransac;
};

struct ShapeMatch {
  double cost = 0;  // C: the mean assignment cost per point of the larger shape (SRC-8)
  // Matched real pairs: template point index, candidate point index.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::size_t template_points = 0, candidate_points = 0;
};

// C never falls below this for shapes of these sizes (dummies cost what they cost, real pairs
// at least 0): lets a search skip candidates that cannot beat a cost it already has.
double cost_lower_bound(std::size_t template_points, std::size_t candidate_points, const MatchOptions& options);

ShapeMatch match_shapes(const DescribedShape& shape_template, const DescribedShape& candidate,
                        const MatchOptions& options = {});

// The RANSAC rigid fit of the matched pairs (candidate → template) and E of eq. 5 under it.
struct ShapeAlignment {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  double error = 0;  // E; infinite when no fit exists
  bool found = false;
};
ShapeAlignment align_shapes(const DescribedShape& shape_template, const DescribedShape& candidate, const ShapeMatch& match,
                            const MatchOptions& options = {});

// E of eq. 5: the smaller of the two RMS residuals after the rigid fit, unmatched points
// counting Δ. Infinite when no rigid fit exists (fewer than three pairs, degenerate).
double alignment_error(const DescribedShape& shape_template, const DescribedShape& candidate, const ShapeMatch& match,
                       const MatchOptions& options = {});

}  // namespace sm::algo
