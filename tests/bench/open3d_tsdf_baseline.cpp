#include "tests/bench/open3d_tsdf_baseline.hpp"

#include <open3d/Open3D.h>

#include <chrono>
#include <cstring>

namespace sm::bench {

Open3dTiming open3d_tsdf(const std::vector<Open3dFrame>& frames, int width, int height, double fx, double fy, double cx,
                         double cy, double voxel, double truncation, double max_depth, bool with_color) {
  using namespace open3d;
  using Clock = std::chrono::steady_clock;
  pipelines::integration::ScalableTSDFVolume volume(
      voxel, truncation,
      with_color ? pipelines::integration::TSDFVolumeColorType::RGB8 : pipelines::integration::TSDFVolumeColorType::NoColor);
  const camera::PinholeCameraIntrinsic intrinsic(width, height, fx, fy, cx, cy);
  Open3dTiming timing;
  for (const auto& f : frames) {
    geometry::Image color, depth;
    color.Prepare(width, height, 3, 1);
    std::memcpy(color.data_.data(), f.rgb->data(), f.rgb->size());
    depth.Prepare(width, height, 1, 2);
    std::memcpy(depth.data_.data(), f.depth_mm->data(), f.depth_mm->size() * 2);
    // Image preparation (depth to float metres) is not timed: only Integrate is.
    const auto rgbd = geometry::RGBDImage::CreateFromColorAndDepth(color, depth, 1000.0, max_depth, false);
    const auto start = Clock::now();
    volume.Integrate(*rgbd, intrinsic, f.world_to_camera);
    timing.integrate_seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  const auto start = Clock::now();
  const auto mesh = volume.ExtractTriangleMesh();
  timing.mesh_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  timing.mesh_vertices = mesh->vertices_.size();
  timing.mesh_faces = mesh->triangles_.size();
  return timing;
}

}  // namespace sm::bench
