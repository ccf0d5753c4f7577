// scenemark reconstruct FRAMES_DIR --trajectory FILE [--format …] [intrinsics] -o DOC: a new
// document from an RGB-D sequence — fused mesh plus its frames (spec/reconstruction.md).
#include <cstdio>
#include <filesystem>

#include "cli/interop_verbs.hpp"
#include "format/camera_poses.hpp"
#include "format/document_store.hpp"
#include "format/image_io.hpp"
#include "format/mesh_io.hpp"
#include "format/rgbd_calibration.hpp"
#include "format/rgbd_frames.hpp"
#include "format/rgbd_sequence.hpp"
#include "ops/reconstruct.hpp"

namespace sm::cli {

namespace {

namespace fs = std::filesystem;

struct ReconstructArgs {
  std::string frames, trajectory, format = "redwood", output;
  std::string calibration, depth_intrinsics, color_to_depth, mesh;
  IntrinsicsArgs intrinsics;
  ops::ReconstructOptions options;
  std::string image_root;
  bool force = false, strict = false;
};

}  // namespace

Verb add_reconstruct(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<ReconstructArgs>();
  auto& tsdf = args->options.tsdf;
  CLI::App* cmd = app.add_subcommand("reconstruct", "Fuse an RGB-D sequence into a new document: mesh and frames");
  cmd->add_option("frames", args->frames, "Folder with color/ and depth/ images")->required();
  cmd->add_option("--trajectory", args->trajectory, "Camera-to-world poses, one per frame")->required();
  cmd->add_option("--format", args->format, "redwood (trajectory.log, also SceneNN) | tum | scannet | plain")
      ->check(CLI::IsMember({"redwood", "scenenn", "tum", "scannet", "plain"}));
  add_intrinsics_options(*cmd, args->intrinsics);
  cmd->add_option("--calibration", args->calibration,
                  "ScanNet's <scene>_info.txt or <scene>.txt: colour and depth intrinsics, colour-to-depth, depth scale")
      ->excludes("--intrinsics");
  cmd->add_option("--depth-intrinsics", args->depth_intrinsics,
                  "Depth camera intrinsics file, when depth and colour differ (the colour's come from --intrinsics)")
      ->excludes("--calibration");
  cmd->add_option("--color-to-depth", args->color_to_depth,
                  "4x4 rigid transform (row by row) from colour to depth camera coordinates; default identity");
  CLI::Option* depth_scale =
      cmd->add_option("--depth-scale", args->options.depth_scale, "Depth units per metre (1000: millimetres, 5000: TUM)");
  cmd->add_option("--voxel", tsdf.voxel_size, "Voxel size, metres");
  cmd->add_option("--truncation", tsdf.truncation, "TSDF truncation distance, metres");
  cmd->add_option("--min-depth", tsdf.min_depth, "Ignore depths nearer than this, metres");
  cmd->add_option("--max-depth", tsdf.max_depth, "Ignore depths further than this, metres");
  cmd->add_option("--mesh", args->mesh,
                  "A mesh made elsewhere (PLY/OBJ; SceneNN's layout): colour it from the frames instead of fusing depth");
  cmd->add_flag("--refine-poses", args->options.refine_poses,
                "Refine the colour cameras' poses for photometric consistency (Zhou & Koltun 2014) before colouring");
  cmd->add_option("-o,--output", args->output, "Document to create (.smk)")->required();
  cmd->add_flag("-f,--force", args->force, "Replace the document if it exists");
  add_image_root_option(*cmd, args->image_root);
  cmd->add_flag("--strict", args->strict, "Treat every warning (a skipped frame) as an error");
  return {cmd, [args, &options, depth_scale]() -> VerbResult {
            const bool depth_scale_given = depth_scale->count() > 0;
            if (auto e = args->options.validate(); !e.empty()) return report(Error(ErrorCode::invalid_argument, e));
            // Colour intrinsics: from the calibration, the flags, or else the generator's
            // intrinsics.txt beside the frames. The depth camera: the calibration's, or
            // --depth-intrinsics, or none (depth registered to colour).
            std::optional<model::Intrinsics> depth_intrinsics;
            Eigen::Matrix4d color_to_depth = Eigen::Matrix4d::Identity();
            Result<model::Intrinsics> intrinsics = model::Intrinsics{};
            if (!args->calibration.empty()) {
              auto calibration = format::read_rgbd_calibration(args->calibration);
              if (!calibration) return report(calibration.error());
              intrinsics = calibration->color;
              depth_intrinsics = calibration->depth;
              color_to_depth = calibration->color_to_depth;
              if (calibration->depth_scale && !depth_scale_given) args->options.depth_scale = *calibration->depth_scale;
            } else {
              IntrinsicsArgs intrinsics_args = args->intrinsics;
              if (!intrinsics_args.given()) intrinsics_args.file = (fs::path(args->frames) / "intrinsics.txt").string();
              intrinsics = read_intrinsics(intrinsics_args);
              if (!intrinsics) return report(intrinsics.error());
              if (!args->depth_intrinsics.empty()) {
                auto d = format::read_intrinsics(fs::path(args->depth_intrinsics), {});
                if (!d) return report(d.error());
                depth_intrinsics = *d;
              }
            }
            if (!args->color_to_depth.empty()) {
              auto m = format::read_matrix4(args->color_to_depth);
              if (!m) return report(m.error());
              if (!model::is_rigid(*m))
                return report(Error(ErrorCode::invalid_argument, "is not a rigid transform", args->color_to_depth));
              color_to_depth = *m;
            }
            const auto format = *format::parse_trajectory_format(args->format);
            auto trajectory = format::read_trajectory(args->trajectory, format);
            if (!trajectory) return report(trajectory.error());
            if (int stop = report_warnings(trajectory->warnings, args->strict); stop != ok) return stop;
            const bool mesh_given = !args->mesh.empty();
            auto paths = format::pair_rgbd_frames(args->frames, *trajectory, format, !mesh_given);
            if (!paths) return report(paths.error());
            std::error_code ec;
            if (!args->force && fs::exists(args->output, ec))
              return report(Error(ErrorCode::already_exists, args->output + " exists (use --force to replace it)"));

            // Image paths relative to the document's folder (or --image-root): the two can move
            // together, and the images stay inside it (IO-56).
            const auto frames = format::reconstruct_frames(*paths, {*intrinsics, depth_intrinsics, color_to_depth},
                                                           image_root(args->image_root, args->output));
            for (const auto& f : frames)
              for (const std::string* image : {&f.frame.color_image, &f.frame.depth_image})
                if (auto problem = model::image_path_problem(*image))
                  return report(Error(ErrorCode::invalid_argument,
                                      *problem + ": write the document inside the frames' folder, or give --image-root (IO-56)"));
            const auto load = [&](std::size_t i) { return format::read_rgbd_images((*paths)[i].color, (*paths)[i].depth); };
            const char* last_stage = "";
            const auto progress = [&](const char* stage, std::size_t done, std::size_t total) {
              if (options.quiet) return;
              if (std::string(stage) != last_stage || done == total || done % 10 == 0)
                std::fprintf(stderr, "  %s %zu/%zu\n", stage, done, total);
              last_stage = stage;
            };
            Progress running(options, "reconstructing " + std::to_string(frames.size()) + " frames");
            const std::string title = (mesh_given ? "Colour " + fs::path(args->mesh).filename().string() + " from " : "Reconstruct ") + std::to_string(frames.size()) + " frames from " +
                                      fs::path(args->frames).filename().string();
            Result<ops::Reconstruction> result = Error(ErrorCode::invalid_argument, "nothing done");
            if (mesh_given) {
              auto mesh = format::read_mesh(args->mesh);
              if (!mesh) return report(mesh.error());
              const auto load_color = [&](std::size_t i) { return format::read_image((*paths)[i].color); };
              result = ops::colorize_mesh(std::move(*mesh), frames, load_color, args->options, change_meta(options, title), progress);
            } else {
              result = ops::reconstruct(frames, load, args->options, change_meta(options, title), progress);
            }
            if (!result) return report(result.error());
            const auto& s = result->stats;
            char detail[200];
            std::snprintf(detail, sizeof detail, "%zu vertices, %zu faces, %zu blocks (fuse %.2f s, mesh %.2f s, colour %.2f s)",
                          s.vertices, s.faces, s.blocks, s.fuse_seconds, s.mesh_seconds, s.color_seconds);
            if (args->options.refine_poses && !options.quiet) {
              if (s.refine_rejected)
                std::fprintf(stderr,
                             "  poses not refined (%.2f s): the refinement raised the photometric cost over the same %zu "
                             "observations from %.5f to %.5f, so every frame keeps its recorded pose\n",
                             s.refine_seconds, s.refine_observations, s.refine_initial_cost, s.refine_final_cost);
              else
                std::fprintf(stderr,
                             "  poses refined in %.2f s: photometric cost over the same %zu observations %.5f -> %.5f, "
                             "%zu frame(s) kept as recorded\n",
                             s.refine_seconds, s.refine_observations, s.refine_initial_cost, s.refine_final_cost,
                             s.refine_kept_frames);
            }
            running.done(detail);
            auto store = format::DocumentStore::create(args->output, std::move(result->history), args->force);
            if (!store) return report(store.error());
            return ok;
          }};
}

}  // namespace sm::cli
