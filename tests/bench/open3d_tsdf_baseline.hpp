#pragma once
// Open3D's ScalableTSDFVolume (the legacy pipeline Debian's libopen3d-dev ships) on the frames
// reconstruct_bench fuses, as the baseline measured in the same run. Kept behind plain arrays in
// its own translation unit so that Open3D's headers meet none of ours; built only when CMake
// finds Open3D (tests/bench/CMakeLists.txt).

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace sm::bench {

struct Open3dFrame {
  const std::vector<std::uint8_t>* rgb = nullptr;     // width × height × 3
  const std::vector<std::uint16_t>* depth_mm = nullptr;
  Eigen::Matrix4d world_to_camera = Eigen::Matrix4d::Identity();
};

struct Open3dTiming {
  std::vector<double> integrate_seconds;  // per frame
  double mesh_seconds = 0;
  std::size_t mesh_vertices = 0, mesh_faces = 0;
};

// Integrates every frame into a fresh ScalableTSDFVolume (voxel, truncation, depth ≤ max_depth;
// colour or not) and extracts its triangle mesh, timing each step.
Open3dTiming open3d_tsdf(const std::vector<Open3dFrame>& frames, int width, int height, double fx, double fy, double cx,
                         double cy, double voxel, double truncation, double max_depth, bool with_color);

}  // namespace sm::bench
