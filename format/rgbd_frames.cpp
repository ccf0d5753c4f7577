#include "format/rgbd_frames.hpp"

namespace sm::format {

namespace fs = std::filesystem;

std::string path_relative_to(const fs::path& p, const fs::path& folder) {
  const fs::path dir = fs::absolute(folder).lexically_normal();
  const fs::path rel = fs::absolute(p).lexically_normal().lexically_relative(dir);
  return (rel.empty() ? fs::absolute(p) : rel).generic_string();
}

std::vector<ops::ReconstructFrame> reconstruct_frames(const std::vector<RgbdFramePaths>& paths, const RgbdCameras& cameras,
                                                      const fs::path& images_folder) {
  std::vector<ops::ReconstructFrame> frames;
  frames.reserve(paths.size());
  for (const auto& p : paths) {
    ops::ReconstructFrame f;
    f.frame.intrinsics = cameras.color;
    f.frame.camera_to_world = p.pose.camera_to_world * cameras.color_to_depth;
    f.depth_intrinsics = cameras.depth;
    f.color_to_depth = cameras.color_to_depth;
    f.frame.timestamp = p.pose.timestamp;
    f.frame.color_image = path_relative_to(p.color, images_folder);
    if (!p.depth.empty()) f.frame.depth_image = path_relative_to(p.depth, images_folder);
    f.color_source = p.color.string();
    f.depth_source = p.depth.empty() ? p.color.string() : p.depth.string();
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace sm::format
