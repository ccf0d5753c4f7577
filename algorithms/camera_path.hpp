#pragma once
// A handheld-scan-like camera path through a room: walking a loop inside the walls at eye
// height, looking across the room, with a little deterministic wobble.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace sm::algo {

struct CameraPathOptions {
  Eigen::Vector3d room_min = Eigen::Vector3d::Zero();  // floor corner (z up)
  Eigen::Vector3d room_max = Eigen::Vector3d(5, 4, 2.7);
  std::size_t frames = 60;
  double eye_height = 1.45;   // metres above the floor
  double wall_margin = 0.8;   // how far inside the walls the loop runs
  std::uint64_t seed = 1;

  std::string validate() const;
};

// Camera-to-world poses (x right, y down, z forward), one per frame, in walking order.
std::vector<Eigen::Matrix4d> camera_path(const CameraPathOptions& options);

// Random-walk pose drift of the kind SLAM accumulates: frame i is perturbed by a rotation and
// translation that grow like a random walk of the given per-frame step sizes.
std::vector<Eigen::Matrix4d> drifted(const std::vector<Eigen::Matrix4d>& poses, double rotation_step_degrees,
                                     double translation_step, std::uint64_t seed);

}  // namespace sm::algo
