#pragma once
// Camera trajectories in the Redwood / SceneNN `trajectory.log` form: per frame a line
// "i i i+1" and the 4×4 camera-to-world matrix, row by row.

#include <Eigen/Core>

#include <filesystem>
#include <vector>

#include "model/error.hpp"

namespace sm::format {

Result<std::vector<Eigen::Matrix4d>> read_trajectory_log(const std::filesystem::path& path);
Status write_trajectory_log(const std::filesystem::path& path, const std::vector<Eigen::Matrix4d>& camera_to_world);

}  // namespace sm::format
