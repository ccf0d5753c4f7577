#pragma once
// An RGB-D sequence's frames as reconstruction takes them (spec/reconstruction.md REC-10 …):
// the cameras of the sequence applied to its paired images. The `reconstruct` command and the
// dataset's `reconstruct` stage both start here.

#include <filesystem>
#include <optional>
#include <vector>

#include "format/rgbd_sequence.hpp"

namespace sm::format {

// The sequence's cameras: the colour camera's intrinsics, the depth camera's when they differ
// (none: depth registered to colour) and the rigid transform from colour to depth.
struct RgbdCameras {
  model::Intrinsics color;
  std::optional<model::Intrinsics> depth;
  Eigen::Matrix4d color_to_depth = Eigen::Matrix4d::Identity();
};

// `p` as seen from `folder`, so a document and its frames can move together (absolute when no
// relative path leads there).
std::string path_relative_to(const std::filesystem::path& p, const std::filesystem::path& folder);

// One frame per paired image set: the trajectory tracks the depth camera, the document's frame
// is the colour camera; image paths are stored relative to `images_folder`.
std::vector<ops::ReconstructFrame> reconstruct_frames(const std::vector<RgbdFramePaths>& paths, const RgbdCameras& cameras,
                                                      const std::filesystem::path& images_folder);

}  // namespace sm::format
