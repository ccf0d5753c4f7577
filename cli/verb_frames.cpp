// scenemark frames add DOC --trajectory FILE --format redwood|tum|scannet|plain [intrinsics]:
// camera frames from a trajectory, recorded as one change (spec/interop.md, IO-50 …).
// scenemark frames relink DOC --images DIR: the frames read their images from DIR again
// (spec/frames2d.md FR2D-51).
#include <charconv>
#include <cstdio>

#include "cli/interop_verbs.hpp"
#include "format/camera_poses.hpp"
#include "format/command_run.hpp"
#include "format/document_store.hpp"
#include "format/frame_images.hpp"

namespace sm::cli {

namespace {

struct FramesArgs {
  std::string document, trajectory, format = "redwood", color, depth;
  IntrinsicsArgs intrinsics;
  bool strict = false;
};

struct RelinkArgs {
  std::string document, images;
};

constexpr int kMaxPatternWidth = 31;  // IO-55: wider than any frame number needs, and what snprintf's buffer holds

// "color/{:06}.png" with frame 42 → "color/000042.png"; "{}" without padding. Nothing when the
// pattern is not one (no `{}`, a width that is not a number of at most kMaxPatternWidth digits).
std::optional<std::string> expand(const std::string& pattern, std::size_t index) {
  if (pattern.empty()) return std::string();
  const auto open = pattern.find('{');
  const auto close = pattern.find('}', open);
  if (open == std::string::npos || close == std::string::npos) return std::nullopt;
  const std::string spec = pattern.substr(open + 1, close - open - 1);
  int width = 0;
  if (!spec.empty()) {
    if (spec.size() < 2 || spec[0] != ':' || spec.find_first_not_of("0123456789", 1) != std::string::npos) return std::nullopt;
    const auto [end, ec] = std::from_chars(spec.data() + 1, spec.data() + spec.size(), width);
    if (ec != std::errc() || end != spec.data() + spec.size() || width > kMaxPatternWidth) return std::nullopt;
  }
  char digits[kMaxPatternWidth + 1];
  std::snprintf(digits, sizeof digits, "%0*zu", width, index);
  return pattern.substr(0, open) + digits + pattern.substr(close + 1);
}

}  // namespace

Verb add_frames(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<FramesArgs>();
  CLI::App* cmd = app.add_subcommand("frames", "Camera frames of a document");
  cmd->require_subcommand(1);
  CLI::App* add = cmd->add_subcommand("add", "Add frames from a camera trajectory, as one change");
  add->add_option("document", args->document, "Document (.smk)")->required();
  add->add_option("--trajectory", args->trajectory, "Trajectory file (ScanNet: the pose/ folder or the scan folder)")->required();
  add->add_option("--format", args->format, "redwood (trajectory.log, also SceneNN) | tum | scannet | plain")
      ->check(CLI::IsMember({"redwood", "scenenn", "tum", "scannet", "plain"}));
  add_intrinsics_options(*add, args->intrinsics);
  add->add_option("--color", args->color, "Colour image path per frame, relative to the document: 'color/{:06}.png'");
  add->add_option("--depth", args->depth, "Depth image path per frame: 'depth/{}.png' ({} is the frame number)");
  add->add_flag("--strict", args->strict, "Treat every warning (a skipped frame) as an error");

  auto relink_args = std::make_shared<RelinkArgs>();
  CLI::App* relink = cmd->add_subcommand(
      "relink", "Point the frames at their image folder again (a copied or moved document), as one change");
  relink->add_option("document", relink_args->document, "Document (.smk)")->required();
  relink->add_option("--images", relink_args->images, "The folder the frames' image paths start from (the scan's folder)")
      ->required();
  auto run_relink = [relink_args, &options]() -> VerbResult {
    const auto folder = std::filesystem::absolute(relink_args->document).lexically_normal().parent_path();
    return record_change(relink_args->document, options, "Relink frame images to " + relink_args->images,
                         [&](ops::ChangeBuilder& b) -> Result<std::string> {
                           auto root = format::relinked_image_root(folder, relink_args->images, b.document());
                           if (!root) return root.error();
                           SM_TRY(b.set_metadata(format::kImageRootKey, *root));
                           return std::to_string(b.document().frames().size()) + " frames now read their images from " +
                                  (root->has_value() ? **root : std::string("the document's folder"));
                         });
  };

  auto run_add = [args, &options]() -> VerbResult {
            for (const auto& [option, pattern] : {std::pair{"--color", &args->color}, std::pair{"--depth", &args->depth}})
              if (const auto first = expand(*pattern, 0); !first) {
                std::fprintf(stderr, "scenemark: error: %s '%s': an image pattern needs one {} or {:0N} with N at most %d\n",
                             option, pattern->c_str(), kMaxPatternWidth);
                return usage;
              } else if (auto problem = model::image_path_problem(*first)) {
                return report(Error(ErrorCode::invalid_argument, *problem + " (IO-56)", option));
              }
            auto intrinsics = read_intrinsics(args->intrinsics);
            if (!intrinsics) return report(intrinsics.error());
            auto trajectory = format::read_trajectory(args->trajectory, *format::parse_trajectory_format(args->format));
            if (!trajectory) return report(trajectory.error());
            if (int stop = report_warnings(trajectory->warnings, args->strict); stop != ok) return stop;
            if (trajectory->frames.empty()) return report(Error(ErrorCode::invalid_argument, args->trajectory + " holds no frame"));

            auto store = open_document(args->document, format::OpenMode::write);
            if (!store) return report(store.error());
            const std::string title = "Add " + std::to_string(trajectory->frames.size()) + " frames from " +
                                      std::filesystem::path(args->trajectory).filename().string();
            auto recorded = store->edit(change_meta(options, title), [&](ops::ChangeBuilder& b) -> Status {
              for (const auto& f : trajectory->frames) {
                model::Frame frame;
                frame.intrinsics = *intrinsics;
                frame.camera_to_world = f.camera_to_world;
                frame.timestamp = f.timestamp;
                frame.color_image = *expand(args->color, f.index);
                frame.depth_image = *expand(args->depth, f.index);
                auto id = b.add_frame(std::move(frame));
                if (!id) return id.error().within("frame " + std::to_string(f.index));
              }
              return {};
            });
            if (!recorded) return report(recorded.error());
            if (!options.quiet) std::fprintf(stderr, "%s\n", title.c_str());
            return finish_edit(*store);
          };
  return {cmd, [relink, run_add, run_relink]() -> VerbResult { return relink->parsed() ? run_relink() : run_add(); }};
}

}  // namespace sm::cli
