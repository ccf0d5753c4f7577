#include "ops/correspondences.hpp"

#include <string>

namespace sm::ops {

algo::Camera frame_camera(const model::Frame& f) {
  const auto& k = f.intrinsics;
  return {k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), f.camera_to_world.inverse()};
}

Result<DocumentCorrespondences> build_correspondences(const model::Document& doc,
                                                      const std::function<void(std::size_t, std::size_t)>& progress) {
  if (!doc.mesh_ptr()) return Error(ErrorCode::invalid_argument, "the document has no mesh to find in its frames");
  DocumentCorrespondences out;
  std::vector<algo::Camera> cameras;
  for (const auto& f : doc.frames()) {
    const std::string name = "frame " + std::to_string(static_cast<std::uint64_t>(f.id)) + " (" + f.color_image + ")";
    if (!model::is_rigid(f.camera_to_world))
      return Error(ErrorCode::invalid_argument, "the pose of " + name + " is not a finite rigid transform");
    if (!model::is_valid(f.intrinsics)) return Error(ErrorCode::invalid_argument, "the intrinsics of " + name + " are not usable");
    out.frames.push_back(f.id);
    cameras.push_back(frame_camera(f));
  }
  const auto& mesh = *doc.mesh_ptr();
  out.cache = std::make_shared<const algo::CorrespondenceCache>(mesh.position_matrix(), mesh.face_matrix(), cameras,
                                                                 algo::CorrespondenceOptions{}, progress);
  return out;
}

}  // namespace sm::ops
