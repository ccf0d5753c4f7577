#pragma once
// An RGB-D sensor's calibration when colour and depth differ (spec/reconstruction.md REC-14 …):
// both cameras' intrinsics, the rigid transform from colour-camera to depth-camera coordinates,
// and the depth scale when the file states it. Read from ScanNet's files:
//   <scene>_info.txt (SensReader's export): m_colorWidth, m_colorHeight, m_depthWidth,
//     m_depthHeight, m_depthShift, m_calibrationColorIntrinsic, m_calibrationDepthIntrinsic
//     (4×4, row by row), m_colorToDepthExtrinsics (4×4; absent: identity, ScanNet's frames are
//     registered);
//   <scene>.txt (the scan metadata): colorWidth, colorHeight, depthWidth, depthHeight, fx_color,
//     fy_color, mx_color, my_color, fx_depth, fy_depth, mx_depth, my_depth,
//     colorToDepthExtrinsics (optional).

#include <Eigen/Core>

#include <filesystem>
#include <optional>

#include "model/error.hpp"
#include "model/frame.hpp"

namespace sm::format {

struct RgbdCalibration {
  model::Intrinsics color, depth;
  Eigen::Matrix4d color_to_depth = Eigen::Matrix4d::Identity();  // p_depth = color_to_depth · p_color
  std::optional<double> depth_scale;                             // depth units per metre
};

// A missing key, a value that is not a number, invalid intrinsics or an extrinsic that is not a
// rigid transform is a corrupt_data error naming the file and the key.
Result<RgbdCalibration> read_rgbd_calibration(const std::filesystem::path& path);

}  // namespace sm::format
