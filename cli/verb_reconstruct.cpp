// scenemark reconstruct FRAMES_DIR --trajectory FILE [--format …] [intrinsics] -o DOC: a new
// document from an RGB-D sequence — fused mesh plus its frames (spec/reconstruction.md).
#include <cstdio>
#include <filesystem>

#include "cli/interop_verbs.hpp"
#include "format/camera_poses.hpp"
#include "format/document_store.hpp"
#include "format/rgbd_sequence.hpp"
#include "ops/reconstruct.hpp"

namespace sm::cli {

namespace {

namespace fs = std::filesystem;

struct ReconstructArgs {
  std::string frames, trajectory, format = "redwood", output;
  IntrinsicsArgs intrinsics;
  ops::ReconstructOptions options;
  bool force = false, strict = false;
};

// `p` as seen from the folder of `document`, so the document and its frames can move together.
std::string relative_to_document(const fs::path& p, const fs::path& document) {
  const fs::path dir = fs::absolute(document).lexically_normal().parent_path();
  const fs::path rel = fs::absolute(p).lexically_normal().lexically_relative(dir);
  return (rel.empty() ? fs::absolute(p) : rel).generic_string();
}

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
  cmd->add_option("--depth-scale", args->options.depth_scale, "Depth units per metre (1000: millimetres, 5000: TUM)");
  cmd->add_option("--voxel", tsdf.voxel_size, "Voxel size, metres");
  cmd->add_option("--truncation", tsdf.truncation, "TSDF truncation distance, metres");
  cmd->add_option("--min-depth", tsdf.min_depth, "Ignore depths nearer than this, metres");
  cmd->add_option("--max-depth", tsdf.max_depth, "Ignore depths further than this, metres");
  cmd->add_option("-o,--output", args->output, "Document to create (.smk)")->required();
  cmd->add_flag("-f,--force", args->force, "Replace the document if it exists");
  cmd->add_flag("--strict", args->strict, "Treat every warning (a skipped frame) as an error");
  return {cmd, [args, &options]() -> VerbResult {
            if (auto e = args->options.validate(); !e.empty()) return report(Error(ErrorCode::invalid_argument, e));
            // Without intrinsics flags, the generator's intrinsics.txt beside the frames.
            IntrinsicsArgs intrinsics_args = args->intrinsics;
            if (!intrinsics_args.given()) intrinsics_args.file = (fs::path(args->frames) / "intrinsics.txt").string();
            auto intrinsics = read_intrinsics(intrinsics_args);
            if (!intrinsics) return report(intrinsics.error());
            const auto format = *format::parse_trajectory_format(args->format);
            auto trajectory = format::read_trajectory(args->trajectory, format);
            if (!trajectory) return report(trajectory.error());
            if (int stop = report_warnings(trajectory->warnings, args->strict); stop != ok) return stop;
            auto paths = format::pair_rgbd_frames(args->frames, *trajectory, format);
            if (!paths) return report(paths.error());
            std::error_code ec;
            if (!args->force && fs::exists(args->output, ec))
              return report(Error(ErrorCode::already_exists, args->output + " exists (use --force to replace it)"));

            std::vector<ops::ReconstructFrame> frames;
            for (const auto& p : *paths) {
              ops::ReconstructFrame f;
              f.frame.intrinsics = *intrinsics;
              f.frame.camera_to_world = p.pose.camera_to_world;
              f.frame.timestamp = p.pose.timestamp;
              f.frame.color_image = relative_to_document(p.color, args->output);
              f.frame.depth_image = relative_to_document(p.depth, args->output);
              f.color_source = p.color.string();
              f.depth_source = p.depth.string();
              frames.push_back(std::move(f));
            }
            const auto load = [&](std::size_t i) { return format::read_rgbd_images((*paths)[i].color, (*paths)[i].depth); };
            const char* last_stage = "";
            const auto progress = [&](const char* stage, std::size_t done, std::size_t total) {
              if (options.quiet) return;
              if (std::string(stage) != last_stage || done == total || done % 10 == 0)
                std::fprintf(stderr, "  %s %zu/%zu\n", stage, done, total);
              last_stage = stage;
            };
            Progress running(options, "reconstructing " + std::to_string(frames.size()) + " frames");
            const std::string title = "Reconstruct " + std::to_string(frames.size()) + " frames from " +
                                      fs::path(args->frames).filename().string();
            auto result = ops::reconstruct(frames, load, args->options, change_meta(options, title), progress);
            if (!result) return report(result.error());
            const auto& s = result->stats;
            char detail[200];
            std::snprintf(detail, sizeof detail, "%zu vertices, %zu faces, %zu blocks (fuse %.2f s, mesh %.2f s, colour %.2f s)",
                          s.vertices, s.faces, s.blocks, s.fuse_seconds, s.mesh_seconds, s.color_seconds);
            running.done(detail);
            auto store = format::DocumentStore::create(args->output, std::move(result->history), args->force);
            if (!store) return report(store.error());
            return ok;
          }};
}

}  // namespace sm::cli
