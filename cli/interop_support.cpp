#include <cstdio>

#include "cli/interop_verbs.hpp"
#include "cli/terminal_text.hpp"
#include "format/camera_poses.hpp"
#include "format/command_run.hpp"

namespace sm::cli {

int report_warnings(const std::vector<std::string>& warnings, bool strict) {
  for (const auto& w : warnings) std::fprintf(stderr, "scenemark: warning: %s\n", terminal_lines(w).c_str());
  Status refused = format::refuse_warnings(warnings, strict);
  return refused ? ok : report(refused.error());
}

Result<std::optional<format::LabelTable>> read_optional_label_table(const std::string& path) {
  if (path.empty()) return std::optional<format::LabelTable>();
  auto table = format::read_label_table(path);
  if (!table) return table.error();
  return std::optional<format::LabelTable>(std::move(*table));
}

void add_image_root_option(CLI::App& cmd, std::string& image_root) {
  cmd.add_option("--image-root", image_root,
                 "Folder the frames' image paths are relative to (default: the document's folder); images stay inside it");
}

std::filesystem::path image_root(const std::string& image_root_option, const std::string& document) {
  const std::filesystem::path root =
      image_root_option.empty() ? std::filesystem::absolute(document).parent_path() : std::filesystem::absolute(image_root_option);
  return root.lexically_normal();
}

void add_intrinsics_options(CLI::App& cmd, IntrinsicsArgs& args) {
  cmd.add_option("--intrinsics", args.file,
                 "Intrinsics file: 'fx fy cx cy [width height]', a ScanNet intrinsic matrix or <scene>.txt, Open3D JSON");
  cmd.add_option("--fx", args.fx, "Focal length x, pixels (overrides the file)");
  cmd.add_option("--fy", args.fy, "Focal length y, pixels");
  cmd.add_option("--cx", args.cx, "Principal point x, pixels");
  cmd.add_option("--cy", args.cy, "Principal point y, pixels");
  cmd.add_option("--width", args.width, "Image width, pixels");
  cmd.add_option("--height", args.height, "Image height, pixels");
}

Result<model::Intrinsics> read_intrinsics(const IntrinsicsArgs& args) {
  return format::read_intrinsics(args.file.empty() ? std::nullopt : std::optional<std::filesystem::path>(args.file),
                                 {args.fx, args.fy, args.cx, args.cy, args.width, args.height});
}

}  // namespace sm::cli
