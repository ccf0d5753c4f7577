#pragma once
// Cameras that frame a scene: from above, from a raised corner, or looking from one point at
// another.

#include <Eigen/Core>

#include "algorithms/rasterize.hpp"

namespace sm::algo {

// A camera at `eye` looking at `target`, image up along `up` (world, z up), with a horizontal
// field of view of `fov_degrees`.
Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up, int width,
               int height, double fov_degrees = 60);

enum class ViewKind { top, iso };

// A camera that shows the whole box `min`–`max` from above (top) or from a raised corner (iso).
Camera framing_camera(const Eigen::Vector3d& min, const Eigen::Vector3d& max, ViewKind kind, int width, int height);

}  // namespace sm::algo
