#pragma once
// An input RGB-D frame: its camera and where its images are.

#include <Eigen/Core>

#include <Eigen/LU>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "model/ids.hpp"

namespace sm::model {

// Pinhole intrinsics of the colour image, in pixels; (0, 0) is the centre of the top-left pixel.
struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::uint32_t width = 0, height = 0;

  bool operator==(const Intrinsics&) const = default;
};

// Largest image side a frame may declare (INV-9): bounds every per-frame allocation.
inline constexpr std::uint32_t kMaxImageSide = 16384;

// A proper rigid transform: finite, last row 0 0 0 1, rotation orthonormal with det +1.
inline bool is_rigid(const Eigen::Matrix4d& m) {
  if (!m.allFinite() || !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1))) return false;
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  return (r.transpose() * r).isIdentity(1e-4) && r.determinant() > 0;
}

// Finite positive focal lengths, finite principal point, 1 … kMaxImageSide pixels a side.
inline bool is_valid(const Intrinsics& k) {
  return k.fx > 0 && k.fy > 0 && std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) &&
         std::isfinite(k.cy) && k.width > 0 && k.height > 0 && k.width <= kMaxImageSide && k.height <= kMaxImageSide;
}

// A frame's image path names a file inside the folder it is read from (the document's, or the
// image root the user gives; IO-56): relative, and not leading out of that folder once "a/../b"
// is read as "b". Empty means no image. Returns what is wrong with `path`, or nothing.
inline std::optional<std::string> image_path_problem(const std::string& path) {
  if (path.empty()) return std::nullopt;
  const std::filesystem::path p(path);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory())
    return "the image path '" + path + "' is absolute; frame images are named relative to the document's folder";
  const std::filesystem::path normal = p.lexically_normal();
  if (normal.empty() || *normal.begin() == ".." || normal == ".")
    return "the image path '" + path + "' leads out of the document's folder";
  return std::nullopt;
}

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
