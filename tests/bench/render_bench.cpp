// Scene generation and frame rendering on a 1.5M-vertex generated room (issue: generated
// scenes). Baseline in the same run: the same frames rendered on one thread.
#include <cstdio>

#include "algorithms/camera_path.hpp"
#include "algorithms/rasterize.hpp"
#include "algorithms/scene_generator.hpp"
#include "algorithms/shade.hpp"
#include "tests/bench/bench_report.hpp"

using namespace sm;

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  bench::Report report("render");
  algo::SceneOptions scene_options;
  scene_options.seed = 1;
  scene_options.target_vertices = quick ? 150'000 : 1'500'000;
  algo::SceneResult scene;
  const double generate = bench::median_seconds(quick ? 1 : 3, [&] { scene = algo::generate_scene(scene_options); });
  std::printf("# %lld vertices, %lld faces\n", static_cast<long long>(scene.positions.rows()),
              static_cast<long long>(scene.faces.rows()));
  report.figure(quick ? "generate_150k" : "generate_1500k", generate, "s", quick ? std::optional<double>{} : 2.0);

  algo::CameraPathOptions path;
  path.room_min = scene.room_bounds.min();
  path.room_max = scene.room_bounds.max();
  path.frames = 10;
  path.wall_margin = 0.6;
  const auto poses = algo::camera_path(path);
  const double chunking = bench::median_seconds(3, [&] { SM_ASSERT_BENCH(!algo::chunk_faces(scene.positions, scene.faces).bounds.empty()); });
  report.figure("chunk_faces_once_per_mesh", chunking * 1e3, "ms");
  const auto chunks = algo::chunk_faces(scene.positions, scene.faces);
  auto frame_time = [&](int threads, const algo::FaceChunks* use) {
    std::size_t i = 0;
    return bench::median_seconds(static_cast<int>(poses.size()), [&] {
      algo::RasterOptions o;
      o.camera.world_to_camera = poses[i++ % poses.size()].inverse();
      o.threads = threads;
      const auto r = algo::rasterize(scene.positions, scene.faces, o, use);
      SM_ASSERT_BENCH(r.face.size() == 640u * 480u);
    });
  };
  report.figure("baseline_rasterize_640x480_unchunked_1thread", frame_time(1, nullptr) * 1e3, "ms");
  report.figure("rasterize_640x480_unchunked", frame_time(0, nullptr) * 1e3, "ms");
  report.figure("rasterize_640x480", frame_time(0, &chunks) * 1e3, "ms", 30.0);

  // The whole colour frame (rasterize + perspective-correct colour interpolation).
  std::vector<std::array<std::uint8_t, 3>> colors(static_cast<std::size_t>(scene.colors.rows()));
  for (std::size_t v = 0; v < colors.size(); ++v)
    for (int k = 0; k < 3; ++k) colors[v][static_cast<std::size_t>(k)] = scene.colors(static_cast<Eigen::Index>(v), k);
  std::size_t i = 0;
  const double colour = bench::median_seconds(10, [&] {
    algo::RasterOptions o;
    o.camera.world_to_camera = poses[i++ % poses.size()].inverse();
    const auto r = algo::rasterize(scene.positions, scene.faces, o, &chunks);
    const auto image = algo::shade(r, scene.positions, scene.faces, colors, o.camera, {});
    SM_ASSERT_BENCH(image.width == 640);
  });
  report.figure("color_frame_640x480", colour * 1e3, "ms");
  return 0;
}
