// TSDF reconstruction (issue 12): integration time per 640×480 frame at 1 cm voxels, marching
// cubes over the fused room, and the median-colour pass, on a generated room's exact frames.
// Baseline in the same run (when built with Open3D, tests/bench/CMakeLists.txt): Open3D's
// ScalableTSDFVolume on the same frames, with the same voxel, truncation and depth range. The
// two alternate pass by pass, so that load from other processes falls on both alike; figures
// are medians over every frame of every pass.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "algorithms/median_vertex_colors.hpp"
#include "algorithms/tsdf_volume.hpp"
#include "ops/generate.hpp"
#include "tests/bench/bench_report.hpp"
#ifdef SM_HAVE_OPEN3D
#include "tests/bench/open3d_tsdf_baseline.hpp"
#endif

using namespace sm;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
#ifdef SM_HAVE_OPEN3D
  // Open3D parallelises with OpenMP, whose threads spin while waiting; on a machine shared with
  // other processes the spinning starves them (Open3D measured 10x slower). Passive waiting is
  // Open3D's best case here; libgomp reads it at load time, hence the re-exec.
  if (!std::getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);
  }
#endif
  const bool quick = bench::quick_mode(argc, argv);
  [[maybe_unused]] bool baseline_wanted = true;  // read only when Open3D is there (SM_HAVE_OPEN3D)
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--no-baseline") == 0) baseline_wanted = false;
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
  std::vector<std::vector<float>> metres(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    metres[i].resize(frames[i].depth_mm.size());
    for (std::size_t p = 0; p < metres[i].size(); ++p) metres[i][p] = static_cast<float>(frames[i].depth_mm[p]) * 0.001f;
  }
  const int passes = quick ? 2 : 3;
  std::vector<double> ours, theirs, theirs_color;
  std::vector<double> ours_mc, theirs_mc;
  algo::MarchingCubesResult mesh;
  std::size_t blocks = 0;
  for (int pass = 0; pass < passes; ++pass) {
    algo::TsdfVolume volume(options);
    for (std::size_t i = 0; i < frames.size(); ++i)
      ours.push_back(bench::median_seconds(1, [&] {
        volume.integrate({static_cast<int>(k.width), static_cast<int>(k.height), metres[i]},
                         camera_of(frames[i].recorded_pose));
      }));
    ours_mc.push_back(bench::median_seconds(1, [&] { mesh = volume.extract_mesh(); }));
    blocks = volume.block_count();
#ifdef SM_HAVE_OPEN3D
    if (!baseline_wanted) continue;
    std::vector<bench::Open3dFrame> o3d;
    for (const auto& f : frames) o3d.push_back({&f.color.pixels, &f.depth_mm, f.recorded_pose.inverse()});
    const auto t = bench::open3d_tsdf(o3d, static_cast<int>(k.width), static_cast<int>(k.height), k.fx, k.fy, k.cx, k.cy,
                                      options.voxel_size, options.truncation, options.max_depth, false);
    theirs.insert(theirs.end(), t.integrate_seconds.begin(), t.integrate_seconds.end());
    theirs_mc.push_back(t.mesh_seconds);
    if (pass == 0) std::printf("# Open3D mesh: %zu vertices, %zu faces\n", t.mesh_vertices, t.mesh_faces);
    // Open3D's default keeps a colour per voxel too (more work than ours): for reference.
    const auto c = bench::open3d_tsdf(o3d, static_cast<int>(k.width), static_cast<int>(k.height), k.fx, k.fy, k.cx, k.cy,
                                      options.voxel_size, options.truncation, options.max_depth, true);
    theirs_color.insert(theirs_color.end(), c.integrate_seconds.begin(), c.integrate_seconds.end());
#endif
  }
  std::printf("# %zu frames 640x480 x %d passes, %zu blocks of 8^3 at 1 cm\n", frames.size(), passes, blocks);
  std::printf("# mesh: %lld vertices, %lld faces\n", static_cast<long long>(mesh.positions.rows()),
              static_cast<long long>(mesh.faces.rows()));
  // Target: faster than Open3D's ScalableTSDFVolume on the same frames (about 170 ms a frame here).
#ifdef SM_HAVE_OPEN3D
  if (baseline_wanted) {
  // The target is Open3D's better mode here (without colour it should do less work, yet it
  // measures slower on this machine: it runs first in each pass and meets fresh pages).
  const double baseline = std::min(median(theirs), median(theirs_color)) * 1e3;
  report.figure("integrate_640x480_1cm_per_frame_median", median(ours) * 1e3, "ms", baseline);
  report.figure("open3d_scalable_tsdf_per_frame_median", median(theirs) * 1e3, "ms");
  report.figure("open3d_scalable_tsdf_rgb8_per_frame_median", median(theirs_color) * 1e3, "ms");
  report.figure("marching_cubes_room_1cm", median(ours_mc), "s", 0.3);
  report.figure("open3d_extract_triangle_mesh", median(theirs_mc), "s");
  } else {
    report.figure("integrate_640x480_1cm_per_frame_median", median(ours) * 1e3, "ms", 170.0);
    report.figure("marching_cubes_room_1cm", median(ours_mc), "s", 0.3);
  }
#else
  std::printf("# built without Open3D: no baseline (install libopen3d-dev and reconfigure)\n");
  report.figure("integrate_640x480_1cm_per_frame_median", median(ours) * 1e3, "ms", 170.0);
  report.figure("marching_cubes_room_1cm", median(ours_mc), "s", 0.3);
#endif

  algo::MedianVertexColors colors(mesh.positions, mesh.faces, {});
  std::vector<double> color_times;
  for (const auto& f : frames)
    color_times.push_back(bench::median_seconds(1, [&] { colors.add_frame(f.color, camera_of(f.recorded_pose)); }));
  const double finish = bench::median_seconds(1, [&] { (void)colors.finish(); });
  report.figure("median_colour_per_frame_median", median(color_times) * 1e3, "ms");
  report.figure("median_colour_finish", finish, "s");
  return 0;
}
