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
//   align_640x480_* figures         item 1 of issue 22 on those frames, which carry real-photo clutter
//                                 (GEN-F8): interior kept (least of the frames), objects lost and chords
//                                 (sums), occlusion-contour distance before → after (means); `raw_` the
//                                 DP without the supported-change rules (FR2D-21 …), in the same run
//   project_1296x968_*, align_1296x968_*  the same on the two real ScanNet photos of ../shared/data
//                                 (skipped without it), with the rasterization alone as the baseline
// Medians of 10 frames each. `--quick`: 150k vertices, 100 frames. `--no-sequence`: the per-frame
// figures only (for profiling). `--vertices N`, `--frames N`: another scene size or sequence length.
// `--sweep`: the supported-change rules' reach and support swept on cluttered generated frames
// (mean IoU against their truth, and item 1's figures) and on the real photos (spec/frames2d.md FR2D-25).
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <tbb/parallel_for.h>

#include "algorithms/canny_edges.hpp"
#include "algorithms/alignment_measure.hpp"
#include "algorithms/contour_alignment.hpp"
#include "algorithms/photo_clutter.hpp"
#include "algorithms/photo_edges.hpp"
#include "algorithms/project_labels.hpp"
#include "algorithms/shade.hpp"
#include "format/document_store.hpp"
#include "format/frame_images.hpp"
#include "format/scene_folder.hpp"
#include "ops/evaluate_2d.hpp"
#include "ops/generate.hpp"
#include "ops/project_masks.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/bench/real_photos.hpp"

using namespace sm;

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  bool sequence = true, sweep = false;
  std::size_t vertices = quick ? 150'000 : 1'500'000, frame_count = quick ? 100 : 1000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-sequence") == 0) sequence = false;
    if (std::strcmp(argv[i], "--sweep") == 0) sweep = true;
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
    std::vector<float> depth;
    std::vector<std::int32_t> truth;  // the instances the colour camera saw
  };
  const auto surfaces = ops::clutter_surfaces(scene->scene);
  std::vector<Frame> frames;
  for (const std::size_t i : sample) {
    auto shifted = options_of(i, 0);
    shifted.camera.world_to_camera = scene->true_poses[i].inverse();
    shifted.camera.cx += request.frames.misregistration;
    shifted.camera.cy += request.frames.misregistration;
    algo::ShadeOptions shading;
    shading.lighting = 0;
    const auto raster = algo::rasterize(positions, faces, shifted, &chunks);
    Frame f;
    f.color = algo::shade(raster, positions, faces, colors, shifted.camera, shading);
    const auto vertex = algo::vertex_at_pixels(raster, positions, faces, shifted.camera);
    f.truth.assign(vertex.size(), -1);
    for (std::size_t p = 0; p < vertex.size(); ++p)
      if (vertex[p] >= 0) f.truth[p] = label_of_vertex[static_cast<std::size_t>(vertex[p])];
    algo::add_photo_clutter(f.color, f.truth, raster.depth, surfaces, shifted.camera, scene->scene.room_bounds, i, {});
    auto projected = algo::project_labels(positions, faces, label_of_vertex, options_of(i, 0), &chunks);
    f.labels = std::move(projected.labels);
    f.depth = std::move(projected.depth);
    frames.push_back(std::move(f));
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
                  const auto r = algo::align_contours(f.labels, algo::photo_edges(f.color, align.canny), align);
                  objects += r.objects;
                  points += r.contour_points;
                }), "ms", 50.0);
  report.figure("align_640x480_cpu_per_frame", 1e3 * (cpu_seconds() - cpu_before) / 10.0, "ms");
  report.figure("align_640x480_objects", static_cast<double>(objects) / 10.0, "objects");
  report.figure("align_640x480_contour_points", static_cast<double>(points) / 10.0, "points");
  // Item 1's figures on these frames, with the rules and without (the paper's DP alone).
  const auto figures = [&](const std::string& prefix, const algo::ContourAlignmentOptions& o) {
    double least_interior = 1, occlusion_before = 0, occlusion_after = 0, iou_projected = 0, iou_aligned = 0;
    std::size_t lost = 0, chords = 0;
    for (const auto& f : frames) {
      const auto edges = algo::photo_edges(f.color, o.canny);
      const auto aligned = algo::align_contours(f.labels, edges, o).labels;
      const auto m = algo::measure_alignment(f.labels, f.depth, aligned, edges);
      least_interior = std::min(least_interior, m.interior_kept);
      lost += m.objects_lost, chords += m.chords;
      occlusion_before += m.occlusion_before / 10.0, occlusion_after += m.occlusion_after / 10.0;
      iou_projected += ops::mean_best_iou(f.truth, f.labels) / 10.0;
      iou_aligned += ops::mean_best_iou(f.truth, aligned) / 10.0;
    }
    report.figure(prefix + "interior_kept_least", least_interior, "", 0.995, "higher");
    report.figure(prefix + "objects_lost", static_cast<double>(lost), "", 0.0);
    report.figure(prefix + "chords", static_cast<double>(chords), "", 0.0);
    report.figure(prefix + "occlusion_distance_before", occlusion_before, "px");
    report.figure(prefix + "occlusion_distance_after", occlusion_after, "px", 0.8 * occlusion_before);
    report.figure(prefix + "mean_iou_projected", iou_projected, "");
    report.figure(prefix + "mean_iou_aligned", iou_aligned, "");
  };
  figures("align_640x480_", align);
  auto raw = align;
  raw.keep_supported = false;
  raw.search = algo::CandidateSearch::nearest;
  raw.supported = {};
  figures("align_640x480_raw_", raw);

  // The real photos, 1296 × 968.
  bench::RealPhotos real;
  if (bench::open_real_photos(real)) {
    const auto& doc = real.store->history().current();
    auto projector = ops::FrameProjector::create(doc);
    SM_ASSERT_BENCH(projector.has_value());
    const ops::ProjectRequest plain;
    const auto source = format::frame_image_source(real.images, doc);
    std::vector<ops::FrameImages> images;
    std::vector<algo::ProjectedLabels> projections;
    for (std::size_t i = 0; i < doc.frames().size(); ++i) {
      auto img = source(i, true, false);
      SM_ASSERT_BENCH(img.has_value());
      images.push_back(std::move(*img));
      auto p = projector->project(i, plain, images.back());
      SM_ASSERT_BENCH(p.has_value());
      projections.push_back(std::move(*p));
    }
    const std::size_t n = doc.frames().size();
    const auto positions_real = doc.mesh().position_matrix();
    const auto faces_real = doc.mesh().face_matrix();
    const auto chunks_real = algo::chunk_faces(positions_real, faces_real);
    const auto camera_of_frame = [&](std::size_t i) {
      const auto& f = doc.frames()[i];
      algo::RasterOptions o;
      o.camera = {f.intrinsics.fx, f.intrinsics.fy, f.intrinsics.cx, f.intrinsics.cy, static_cast<int>(f.intrinsics.width),
                  static_cast<int>(f.intrinsics.height), f.camera_to_world.inverse()};
      o.far = 50;
      o.threads = 1;
      return o;
    };
    std::printf("# real photos: %zu frames, %zu vertices, %zu faces\n", n, doc.mesh().vertex_count(), doc.mesh().face_count());
    // A frame's projection on one thread (frames run in parallel, one a core), its
    // rasterization alone, and both frames projected on both cores as `project` does it.
    report.figure("baseline_rasterize_1296x968_1thread", 1e3 * bench::median_seconds(10, [&] {
                    SM_ASSERT_BENCH(!algo::rasterize(positions_real, faces_real, camera_of_frame(next++ % n), &chunks_real).face.empty());
                  }), "ms");
    report.figure("project_1296x968_1thread", 1e3 * bench::median_seconds(10, [&] {
                    SM_ASSERT_BENCH(projector->project(next++ % n, plain, images[0]).has_value());
                  }), "ms");
    double cpu = cpu_seconds();
    for (int r = 0; r < 10; ++r) SM_ASSERT_BENCH(projector->project(static_cast<std::size_t>(r) % n, plain, images[0]).has_value());
    report.figure("project_1296x968_cpu_per_frame", 1e2 * (cpu_seconds() - cpu), "ms");
    report.figure("project_1296x968_per_frame", 1e3 / static_cast<double>(n) * bench::median_seconds(5, [&] {
                    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { SM_ASSERT_BENCH(projector->project(i, plain, images[0]).has_value()); });
                  }), "ms", 25.0);
    report.figure("canny_1296x968", 1e3 * bench::median_seconds(10, [&] {
                    SM_ASSERT_BENCH(!algo::photo_edges(images[next++ % n].color, align.canny).edges.empty());
                  }), "ms");
    report.figure("align_1296x968", 1e3 * bench::median_seconds(10, [&] {
                    const std::size_t i = next++ % n;
                    SM_ASSERT_BENCH(!algo::align_contours(projections[i].labels, algo::photo_edges(images[i].color, align.canny), align).labels.empty());
                  }), "ms", 100.0);
    cpu = cpu_seconds();
    for (int r = 0; r < 10; ++r) {
      const std::size_t i = static_cast<std::size_t>(r) % n;
      SM_ASSERT_BENCH(!algo::align_contours(projections[i].labels, algo::photo_edges(images[i].color, align.canny), align).labels.empty());
    }
    report.figure("align_1296x968_cpu_per_frame", 1e2 * (cpu_seconds() - cpu), "ms");
    report.figure("align_1296x968_raw", 1e3 * bench::median_seconds(4, [&] {
                    const std::size_t i = next++ % n;
                    SM_ASSERT_BENCH(!algo::align_contours(projections[i].labels, algo::photo_edges(images[i].color, align.canny), raw).labels.empty());
                  }), "ms");
    for (const auto& [prefix, o] : {std::pair<std::string, algo::ContourAlignmentOptions>{"", align}, {"raw_", raw}})
      for (std::size_t i = 0; i < n; ++i) {
        const auto edges = algo::photo_edges(images[i].color, o.canny);
        const auto aligned = algo::align_contours(projections[i].labels, edges, o).labels;
        const auto m = algo::measure_alignment(projections[i].labels, projections[i].depth, aligned, edges);
        const std::string name = "photo" + std::to_string(i) + "_" + prefix;
        report.figure(name + "interior_kept", m.interior_kept, "", 0.995, "higher");
        report.figure(name + "objects_lost", static_cast<double>(m.objects_lost), "", 0.0);
        report.figure(name + "chords", static_cast<double>(m.chords), "", 0.0);
        report.figure(name + "occlusion_distance_before", m.occlusion_before, "px");
        report.figure(name + "occlusion_distance_after", m.occlusion_after, "px", 0.8 * m.occlusion_before);
        report.figure(name + "boundary_distance_before", m.boundary_before, "px");
        report.figure(name + "boundary_distance_after", m.boundary_after, "px");
      }
    if (sweep)
      for (const double reach : {0.005, 0.009, 0.015, 0.025})
        for (const double support : {0.5, 0.75, 0.9}) {
          auto o = align;
          o.supported.reach_fraction = o.supported.chord_fraction = reach;
          o.supported.min_support = support;
          double least = 1, gain = 0, iou = 0, gen_gain = 0;
          std::size_t lost = 0, chords = 0, gen_lost = 0, gen_chords = 0;
          for (std::size_t i = 0; i < n; ++i) {
            const auto edges = algo::photo_edges(images[i].color, o.canny);
            const auto m = algo::measure_alignment(projections[i].labels, projections[i].depth,
                                                   algo::align_contours(projections[i].labels, edges, o).labels, edges);
            least = std::min(least, m.interior_kept), lost += m.objects_lost, chords += m.chords;
            gain += m.occlusion_gain() / static_cast<double>(n);
          }
          for (const auto& f : frames) {
            const auto edges = algo::photo_edges(f.color, o.canny);
            const auto aligned = algo::align_contours(f.labels, edges, o).labels;
            const auto m = algo::measure_alignment(f.labels, f.depth, aligned, edges);
            least = std::min(least, m.interior_kept), gen_lost += m.objects_lost, gen_chords += m.chords;
            gen_gain += m.occlusion_gain() / 10.0;
            iou += ops::mean_best_iou(f.truth, aligned) / 10.0;
          }
          std::printf("# sweep reach %.3f support %.2f: photos occlusion gain %.3f, lost %zu, chords %zu | generated IoU %.4f, "
                      "occlusion gain %.3f, lost %zu, chords %zu | least interior kept %.4f\n",
                      reach, support, gain, lost, chords, iou, gen_gain, gen_lost, gen_chords, least);
        }
  } else {
    std::printf("# real photos: ../shared/data/scannet/scene0000_00-frames is absent, 1296x968 figures skipped\n");
  }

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
