#pragma once
// Rigid alignment of point correspondences (paper §7.2): Horn's closed-form absolute orientation
// with unit quaternions (Horn 1987), and RANSAC over triples of correspondences around it, since
// shape-context matches contain wrong pairs (symmetric parts swap) that a least-squares fit
// over all of them would follow. spec/search.md SRC-9, SRC-10.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <span>

namespace sm::algo {

// The rotation and translation T minimising Σ ‖target_i − T·source_i‖²; none for fewer than three
// pairs or a degenerate (collinear) configuration.
std::optional<Eigen::Isometry3d> horn_alignment(std::span<const Eigen::Vector3d> source,
                                                std::span<const Eigen::Vector3d> target);

struct RansacOptions {
  int iterations = 100;
  double inlier_distance = 0.1;  // metres
  std::uint64_t seed = 1;
};

struct RansacAlignment {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  std::size_t inliers = 0;
  bool found = false;
};

// The hypothesis from three random pairs with the most inliers, refitted to all of its inliers.
// Deterministic for a given seed.
RansacAlignment ransac_alignment(std::span<const Eigen::Vector3d> source, std::span<const Eigen::Vector3d> target,
                                 const RansacOptions& options = {});

}  // namespace sm::algo
