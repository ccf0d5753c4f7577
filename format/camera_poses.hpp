#pragma once
// Camera trajectories and intrinsics in the forms RGB-D datasets ship them (spec/interop.md,
// IO-50 …), all camera-to-world with the camera looking down +z, x right, y down:
//   redwood  Redwood / SceneNN trajectory.log: "i j n" then the 4×4 matrix, per frame;
//   tum      TUM RGB-D: "timestamp tx ty tz qx qy qz qw" a line, '#' comments;
//   plain    "tx ty tz qx qy qz qw" a line (slambook's pose.txt), '#' comments;
//   scannet  ScanNet's exported pose/<frame>.txt files, one 4×4 matrix each, in frame order
//            (the path is the pose folder or the scan folder holding it).
// Intrinsics files, told apart by their content: the generator's `fx fy cx cy width height`,
// ScanNet's intrinsic_color.txt (a 4×4 or 3×3 matrix; the size comes from flags), ScanNet's
// `<scene>.txt` (fx_color = …, colorWidth = …), Open3D's camera JSON.

#include <Eigen/Core>

#include <filesystem>
#include <map>
#include <string_view>
#include <optional>
#include <string>
#include <vector>

#include "model/error.hpp"
#include "model/frame.hpp"

namespace sm::format {

enum class TrajectoryFormat { redwood, tum, scannet, plain };

std::optional<TrajectoryFormat> parse_trajectory_format(const std::string& name);

struct PosedFrame {
  Eigen::Matrix4d camera_to_world = Eigen::Matrix4d::Identity();
  double timestamp = 0;    // seconds (TUM), else 0
  std::size_t index = 0;   // frame number: the ScanNet file's, else the position in the file
};

struct Trajectory {
  std::vector<PosedFrame> frames;
  std::vector<std::string> warnings;  // frames skipped (ScanNet's invalid, -inf poses), each named
};

// A malformed line or matrix, or a pose that is not a rigid transform, is a corrupt_data error
// naming the file and the line.
Result<Trajectory> read_trajectory(const std::filesystem::path& path, TrajectoryFormat format);

// Values given by flags, which override the file's.
struct IntrinsicsOverrides {
  std::optional<double> fx, fy, cx, cy;
  std::optional<std::uint32_t> width, height;
};

// From a file (optional) and the overrides; every value must be known in the end.
Result<model::Intrinsics> read_intrinsics(const std::optional<std::filesystem::path>& path, const IntrinsicsOverrides& overrides);

// ScanNet's exported forms: pose/<frame>.txt (the 4×4 camera-to-world matrix, row by row) and
// the scan metadata `<scene>.txt` with the colour camera (colorWidth, colorHeight, fx_color,
// fy_color, mx_color, my_color, numColorFrames). Atomic.
Status write_scannet_pose(const std::filesystem::path& path, const Eigen::Matrix4d& camera_to_world);
Status write_scannet_scan_info(const std::filesystem::path& path, const model::Intrinsics& colour, std::size_t frames);

// Helpers of the readers above, shared by format/rgbd_calibration: `key = value` lines (ScanNet's
// metadata; values trimmed), whitespace-separated numbers (nullopt if any is not one), a file
// holding one 4×4 matrix row by row.
std::map<std::string, std::string> parse_key_values(const std::string& text);
std::optional<std::vector<double>> parse_numbers(std::string_view text);
Result<Eigen::Matrix4d> read_matrix4(const std::filesystem::path& path);

// A rotation and translation from a quaternion (x y z w, normalised here) and a position.
std::optional<Eigen::Matrix4d> pose_from_quaternion(const Eigen::Vector3d& t, double qx, double qy, double qz, double qw);

}  // namespace sm::format
