#pragma once
// An input RGB-D frame: its camera and where its images are.

#include <Eigen/Core>

#include <cstdint>
#include <string>

#include "model/ids.hpp"

namespace sm::model {

// Pinhole intrinsics of the colour image, in pixels; (0, 0) is the centre of the top-left pixel.
struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::uint32_t width = 0, height = 0;

  bool operator==(const Intrinsics&) const = default;
};

struct Frame {
  FrameId id = FrameId::none;
  Intrinsics intrinsics;
  Eigen::Matrix4d camera_to_world = Eigen::Matrix4d::Identity();  // x right, y down, z forward
  std::string color_image;  // path relative to the document's folder
  std::string depth_image;  // path relative to the document's folder, 16-bit millimetres
  double timestamp = 0;     // seconds, as the source gave it

  bool operator==(const Frame& o) const {
    return id == o.id && intrinsics == o.intrinsics && camera_to_world == o.camera_to_world &&
           color_image == o.color_image && depth_image == o.depth_image && timestamp == o.timestamp;
  }
};

}  // namespace sm::model
