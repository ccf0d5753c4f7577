#include "format/scene_folder.hpp"

#include "format/staged_folder.hpp"

#include <cstdio>

#include "format/atomic_file.hpp"
#include "format/document_file.hpp"
#include "format/image_io.hpp"
#include "format/mesh_io.hpp"
#include "format/trajectory.hpp"
#include "ops/scannet_categories.hpp"

namespace sm::format {

namespace {

Status write_text(const std::filesystem::path& path, const std::string& text) {
  return write_atomically(path, [&](int fd) { return write_all(fd, std::as_bytes(std::span(text.data(), text.size())), path.string()); });
}

Status write_contents(const std::filesystem::path& dir, const ops::GeneratedScene& scene, const ops::GenerateRequest& request,
                      SceneFolderReport& report, const std::function<void(std::size_t, std::size_t)>& progress) {
  SM_TRY(write_ply(dir / "scene.ply", *scene.mesh));
  SM_TRY(save_document(dir / "scene.smk", ops::scene_document(scene, request)));
  SM_TRY(save_document(dir / "ground_truth.smk", ops::ground_truth_document(scene, request)));

  std::string table = "id\tcategory\tmodel\tnyu40id\tscannet_id\tvertices\n";
  for (const auto& i : scene.scene.instances) {
    const auto c = ops::scannet_category(i.category);
    table += std::to_string(i.id) + "\t" + i.category + "\t" + i.model + "\t" + (c ? std::to_string(c->nyu40_id) : "") +
             "\t" + (c ? std::to_string(c->scannet_id) : "") + "\t" + std::to_string(i.vertex_count) + "\n";
  }
  SM_TRY(write_text(dir / "instances.tsv", table));
  if (scene.true_poses.empty()) return {};

  const auto& k = scene.intrinsics;
  char line[256];
  std::snprintf(line, sizeof line, "# fx fy cx cy width height\n%.10g %.10g %.10g %.10g %u %u\n", k.fx, k.fy, k.cx, k.cy,
                k.width, k.height);
  SM_TRY(write_text(dir / "intrinsics.txt", line));
  SM_TRY(write_trajectory_log(dir / "trajectory.log", scene.recorded_poses));
  SM_TRY(write_trajectory_log(dir / "trajectory_true.log", scene.true_poses));
  for (const char* sub : {"color", "depth", "instance"}) std::filesystem::create_directories(dir / sub);
  return ops::render_frames(scene, request.frames, [&](const ops::GeneratedFrame& f) -> Status {
    const std::string name = ops::frame_file_name(f.index);
    SM_TRY(write_image(dir / "color" / name, f.color));
    SM_TRY(write_png16(dir / "depth" / name, static_cast<int>(k.width), static_cast<int>(k.height), f.depth_mm));
    SM_TRY(write_png16(dir / "instance" / name, static_cast<int>(k.width), static_cast<int>(k.height), f.instance));
    ++report.frames_written;
    if (progress) progress(report.frames_written, scene.true_poses.size());
    return {};
  });
}

}  // namespace

Result<SceneFolderReport> write_scene_folder(const std::filesystem::path& dir, const ops::GeneratedScene& scene,
                                             const ops::GenerateRequest& request, bool overwrite,
                                             const std::function<void(std::size_t, std::size_t)>& progress) {
  // The folder appears complete or not at all (the generator's parent folders are made first).
  std::error_code ec;
  std::filesystem::create_directories(dir.has_parent_path() ? dir.parent_path() : std::filesystem::path("."), ec);
  SceneFolderReport report;
  SM_TRY(write_folder_atomically(dir, overwrite, [&](const std::filesystem::path& staging) {
    return write_contents(staging, scene, request, report, progress);
  }));
  return report;
}

}  // namespace sm::format
