// 2D segmentation of the frames (issue 11, spec/frames2d.md) on a 1.5M-vertex generated room:
//   project_640x480               regions → one frame's labels (rasterize + nearest vertex), both cores   target 30 ms
//   baseline_rasterize_640x480    the rasterization alone, in the same run
//   project_640x480_1thread       the projection on one thread
//   canny_640x480                 Canny of the colour frame
//   align_640x480                 contour alignment of one frame (Canny included), about ten objects      target 50 ms
//   align_640x480_objects, align_640x480_contour_points   what that frame held
//   align_640x480_cpu_per_frame   CPU time (all threads) of one alignment: its work, less sensitive to other load
//   sequence_1000_frames_total    `project --align` of 1,000 frames end to end: PNGs read from disk, both
//                                 cores, masks recorded in one change (the files are generated first, not timed)
//   sequence_1000_frames_per_frame
// Medians of 10 frames each. `--quick`: 150k vertices, 100 frames. `--no-sequence`: the per-frame
// figures only (for profiling). `--vertices N`, `--frames N`: another scene size or sequence length.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "algorithms/canny_edges.hpp"
#include "algorithms/contour_alignment.hpp"
#include "algorithms/project_labels.hpp"
#include "algorithms/shade.hpp"
#include "format/document_store.hpp"
#include "format/frame_images.hpp"
#include "format/scene_folder.hpp"
#include "ops/generate.hpp"
#include "ops/project_masks.hpp"
#include "tests/bench/bench_report.hpp"

using namespace sm;

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  bool sequence = true;
  std::size_t vertices = quick ? 150'000 : 1'500'000, frame_count = quick ? 100 : 1000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-sequence") == 0) sequence = false;
    if (std::strcmp(argv[i], "--vertices") == 0 && i + 1 < argc) vertices = std::strtoull(argv[++i], nullptr, 10);
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) frame_count = std::strtoull(argv[++i], nullptr, 10);
  }
  bench::Report report("frames");
  ops::GenerateRequest request;
  request.scene.seed = 3;
  request.scene.target_vertices = vertices;
  request.frames.count = frame_count;
  request.frames.misregistration = 4;
  request.frames.pose_drift = 0.02;
  auto scene = ops::generate(request);
  SM_ASSERT_BENCH(scene.has_value());
  std::printf("# %zu vertices, %zu faces, %zu instances\n", scene->mesh->vertex_count(), scene->mesh->face_count(),
              scene->scene.instances.size());
  const auto positions = scene->mesh->position_matrix();
  const auto faces = scene->mesh->face_matrix();
  const auto chunks = algo::chunk_faces(positions, faces);
  std::vector<std::int32_t> label_of_vertex(scene->mesh->vertex_count());
  for (std::size_t v = 0; v < label_of_vertex.size(); ++v)
    label_of_vertex[v] = static_cast<std::int32_t>(scene->scene.instance_of_vertex(static_cast<Eigen::Index>(v)));
  const auto& k = scene->intrinsics;
  const auto options_of = [&](std::size_t i, int threads) {
    algo::RasterOptions o;
    o.camera = {k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), scene->recorded_poses[i].inverse()};
    o.far = 50;
    o.threads = threads;
    return o;
  };
  // Ten frames spread over the path.
  std::vector<std::size_t> sample;
  for (std::size_t i = 0; i < 10; ++i) sample.push_back(i * scene->recorded_poses.size() / 10);
  std::size_t next = 0;
  report.figure("baseline_rasterize_640x480", 1e3 * bench::median_seconds(10, [&] {
                  SM_ASSERT_BENCH(!algo::rasterize(positions, faces, options_of(sample[next++ % 10], 0), &chunks).face.empty());
                }), "ms");
  report.figure("project_640x480", 1e3 * bench::median_seconds(10, [&] {
                  SM_ASSERT_BENCH(!algo::project_labels(positions, faces, label_of_vertex, options_of(sample[next++ % 10], 0), &chunks).labels.empty());
                }), "ms", 30.0);
  report.figure("project_640x480_1thread", 1e3 * bench::median_seconds(10, [&] {
                  SM_ASSERT_BENCH(!algo::project_labels(positions, faces, label_of_vertex, options_of(sample[next++ % 10], 1), &chunks).labels.empty());
                }), "ms");

  // One frame's alignment: its colour image (misregistered) and its projection.
  std::vector<std::array<std::uint8_t, 3>> colors(scene->mesh->colors().begin(), scene->mesh->colors().end());
  struct Frame {
    algo::RgbImage color;
    std::vector<std::int32_t> labels;
  };
  std::vector<Frame> frames;
  for (const std::size_t i : sample) {
    auto shifted = options_of(i, 0);
    shifted.camera.world_to_camera = scene->true_poses[i].inverse();
    shifted.camera.cx += request.frames.misregistration;
    shifted.camera.cy += request.frames.misregistration;
    algo::ShadeOptions shading;
    shading.lighting = 0;
    const auto raster = algo::rasterize(positions, faces, shifted, &chunks);
    frames.push_back({algo::shade(raster, positions, faces, colors, shifted.camera, shading),
                      algo::project_labels(positions, faces, label_of_vertex, options_of(i, 0), &chunks).labels});
  }
  const algo::ContourAlignmentOptions align;
  report.figure("canny_640x480", 1e3 * bench::median_seconds(10, [&] {
                  SM_ASSERT_BENCH(!algo::canny_edges(frames[next++ % 10].color, align.canny).empty());
                }), "ms");
  std::size_t objects = 0, points = 0;
  // CPU time of the process (all threads) over the ten alignments: what a frame costs in work,
  // whatever else the machine runs; the wall-clock median is the target's figure.
  const auto cpu_seconds = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  const double cpu_before = cpu_seconds();
  report.figure("align_640x480", 1e3 * bench::median_seconds(10, [&] {
                  const auto& f = frames[next++ % 10];
                  const auto r = algo::align_contours(640, 480, f.labels, algo::canny_edges(f.color, align.canny), align);
                  objects += r.objects;
                  points += r.contour_points;
                }), "ms", 50.0);
  report.figure("align_640x480_cpu_per_frame", 1e3 * (cpu_seconds() - cpu_before) / 10.0, "ms");
  report.figure("align_640x480_objects", static_cast<double>(objects) / 10.0, "objects");
  report.figure("align_640x480_contour_points", static_cast<double>(points) / 10.0, "points");

  if (!sequence) return 0;
  // The whole sequence, from files.
  const auto dir = std::filesystem::temp_directory_path() / ("scenemark_frames_bench_" + std::to_string(::getpid()));
  std::printf("# writing %zu frames to %s (not timed)\n", request.frames.count, dir.string().c_str());
  SM_ASSERT_BENCH(format::write_scene_folder(dir, *scene, request, true).has_value());
  {
    auto store = format::DocumentStore::open(dir / "ground_truth.smk", format::OpenMode::write);
    SM_ASSERT_BENCH(store.has_value());
    ops::ProjectRequest project;
    project.align = true;
    ops::ProjectReport result;
    const auto start = std::chrono::steady_clock::now();
    auto done = store->edit({"bench", 0, "Project and align", ""}, [&](ops::ChangeBuilder& b) -> Status {
      auto r = ops::project_masks(b, project, format::frame_image_source(dir, b.document()));
      if (!r) return r.error();
      result = *r;
      return {};
    });
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    SM_ASSERT_BENCH(done.has_value());
    const std::string name = "sequence_" + std::to_string(request.frames.count) + "_frames";
    report.figure(name + "_total", total, "s");
    report.figure(name + "_per_frame", 1e3 * total / static_cast<double>(result.frames), "ms");
  }
  std::filesystem::remove_all(dir);
  return 0;
}
