#pragma once
// A coordinate frame fixed to a point cloud rather than to the world: origin at the centroid,
// axes along the principal directions (decreasing variance), each of the first two pointing
// where the points' third moment along it is positive, the third completing a right-handed
// frame. A rigid motion of the points moves the frame with them, so anything laid out in it
// (the search windows of §7.3) does not depend on how the scene was placed (SRC-14).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <span>

namespace sm::algo {

// World → frame. Identity for fewer than two points.
Eigen::Isometry3d principal_frame(std::span<const Eigen::Vector3f> points);

}  // namespace sm::algo
