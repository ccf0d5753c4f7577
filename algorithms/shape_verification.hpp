#pragma once
// Verification after alignment (spec/search.md SRC-47): the shape-context pairs that RANSAC fits
// slide along smooth surfaces, so E says little about whether two shapes really lie on each
// other. Here the fit is refined by trimmed point-to-point ICP and then measured directly: the
// share of each shape's points that have a point of the other shape within a radius scaled to
// the sampling, and (when both carry colours) how far apart the colours of those close pairs
// are. No learned model: geometry of the two point sets only.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <span>

namespace sm::algo {

struct VerificationOptions {
  int icp_iterations = 8;
  // A point is on the other shape when it lies within this × the template's sample spacing
  // (the median distance from a template point to its nearest neighbour).
  double radius_factor = 2.0;
};

struct Verification {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // candidate → template, refined
  double template_covered = 0;   // share of template points with a candidate point near
  double candidate_covered = 0;  // share of candidate points with a template point near
  double radius = 0;             // metres
  // Mean RGB distance (0 … 1, over the three channels' Euclidean norm / √3) of the near pairs;
  // 0 without colours.
  double color_distance = 0;
  // The smaller of the two shares: a copy lies on the template and the template on it.
  double overlap() const { return std::min(template_covered, candidate_covered); }
};

// `start` maps the candidate onto the template (RANSAC's fit). Colours are per point (0 … 255
// as floats) or empty.
Verification verify_alignment(std::span<const Eigen::Vector3f> template_points,
                              std::span<const Eigen::Vector3f> candidate_points, const Eigen::Isometry3d& start,
                              std::span<const Eigen::Vector3f> template_colors = {},
                              std::span<const Eigen::Vector3f> candidate_colors = {},
                              const VerificationOptions& options = {});

}  // namespace sm::algo
