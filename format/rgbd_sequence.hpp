#pragma once
// An RGB-D sequence on disk (spec/reconstruction.md REC-10 …): a folder with `color/` and
// `depth/` subfolders (the layout of the generator, Redwood, SceneNN, ScanNet's export and
// slambook), paired with a trajectory. Images are ordered by the number in their name
// (1.png < 2.png < 10.png), falling back to the name; the k-th colour image, the k-th depth image
// and the k-th pose form frame k. ScanNet skips frames with invalid poses, so with ScanNet
// trajectories images are matched by their number instead.

#include <filesystem>
#include <vector>

#include "format/camera_poses.hpp"
#include "model/error.hpp"
#include "ops/reconstruct.hpp"

namespace sm::format {

struct RgbdFramePaths {
  std::filesystem::path color, depth;
  PosedFrame pose;
};

// Colour: .png .jpg .jpeg; depth: .png .pgm (16-bit). Errors name the folder that is missing or
// whose image count disagrees with the trajectory.
// need_depth false: only colour is paired (colouring a given mesh, REC-22); depth paths stay empty.
Result<std::vector<RgbdFramePaths>> pair_rgbd_frames(const std::filesystem::path& frames_dir, const Trajectory& trajectory,
                                                     TrajectoryFormat format, bool need_depth = true);

// Both images of a frame; a file that cannot be read, or a depth image that is not 16-bit, is an
// error naming it.
Result<ops::RgbdImages> read_rgbd_images(const std::filesystem::path& color, const std::filesystem::path& depth);

}  // namespace sm::format
