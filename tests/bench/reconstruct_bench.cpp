// TSDF reconstruction (issue 12): integration time per 640×480 frame at 1 cm voxels, marching
// cubes over the fused room, and the median-colour pass, on a generated room's exact frames.
// Open3D's ScalableTSDFVolume baseline is not measured here (see spec/reconstruction.md).
#include <cstdio>
#include <cstdlib>

#include "algorithms/median_vertex_colors.hpp"
#include "algorithms/tsdf_volume.hpp"
#include "ops/generate.hpp"
#include "tests/bench/bench_report.hpp"

using namespace sm;

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  bench::Report report("reconstruct");
  ops::GenerateRequest request;
  request.scene.seed = 1;
  request.scene.target_vertices = quick ? 100'000 : 400'000;
  request.frames.count = quick ? 8 : 30;
  request.frames.width = 640;
  request.frames.height = 480;
  auto scene = ops::generate(request);
  if (!scene) {
    std::fprintf(stderr, "%s\n", scene.error().what().c_str());
    return 1;
  }
  std::vector<ops::GeneratedFrame> frames;
  if (!ops::render_frames(*scene, request.frames, [&](const ops::GeneratedFrame& f) -> Status {
         frames.push_back(f);
         return {};
       }).ok())
    return 1;
  const auto& k = scene->intrinsics;
  auto camera_of = [&](const Eigen::Matrix4d& pose) {
    return algo::Camera{k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), pose.inverse()};
  };

  algo::TsdfOptions options;
  options.voxel_size = 0.01;
  options.truncation = 0.04;
  options.max_depth = 4.0;
  algo::TsdfVolume volume(options);
  std::vector<float> metres;
  double integrate_total = 0;
  for (const auto& f : frames) {
    metres.resize(f.depth_mm.size());
    for (std::size_t p = 0; p < metres.size(); ++p) metres[p] = static_cast<float>(f.depth_mm[p]) * 0.001f;
    integrate_total += bench::median_seconds(1, [&] {
      volume.integrate({static_cast<int>(k.width), static_cast<int>(k.height), metres}, camera_of(f.recorded_pose));
    });
  }
  std::printf("# %zu frames 640x480, %zu blocks of 8^3 at 1 cm\n", frames.size(), volume.block_count());
  // Target: faster than Open3D's ScalableTSDFVolume, about 170 ms a frame on this machine.
  report.figure("integrate_640x480_1cm_per_frame", integrate_total / frames.size() * 1e3, "ms", 170.0);

  algo::MarchingCubesResult mesh;
  const double mc = bench::median_seconds(quick ? 1 : 3, [&] { mesh = volume.extract_mesh(); });
  std::printf("# mesh: %lld vertices, %lld faces\n", static_cast<long long>(mesh.positions.rows()),
              static_cast<long long>(mesh.faces.rows()));
  report.figure("marching_cubes_room_1cm", mc, "s", 0.3);

  algo::MedianVertexColors colors(mesh.positions, mesh.faces, {});
  double color_total = 0;
  for (const auto& f : frames)
    color_total += bench::median_seconds(1, [&] { colors.add_frame(f.color, camera_of(f.recorded_pose)); });
  const double finish = bench::median_seconds(1, [&] { (void)colors.finish(); });
  report.figure("median_colour_per_frame", color_total / frames.size() * 1e3, "ms");
  report.figure("median_colour_finish", finish, "s");
  return 0;
}
