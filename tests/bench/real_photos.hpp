#pragma once
// The real photos of ../shared/data (scannet/scene0000_00-frames: two 1296 × 968 ScanNet colour
// frames with poses) over the real scan, as a document in a temporary folder, for the benches:
// imported and framed as `import scannet` and `frames add` do it (the commands). Frame
// image paths stay inside the document's folder (IO-56), so the document names the photos under
// an image root, the data's frames folder (CLI-81's `--image-root`, as a user keeps them).

#include <unistd.h>

#include <filesystem>
#include <optional>

#include "format/camera_poses.hpp"
#include "format/document_store.hpp"
#include "format/label_table.hpp"
#include "format/scene_import.hpp"

namespace sm::bench {

struct RealPhotos {
  std::filesystem::path folder;  // the temporary folder holding the document
  std::filesystem::path images;  // the image root its frames' paths are relative to
  std::optional<format::DocumentStore> store;
  ~RealPhotos() {
    store.reset();
    if (!folder.empty()) std::filesystem::remove_all(folder);
  }
};

inline std::filesystem::path shared_data() {
  if (const char* d = std::getenv("SM_SHARED_DATA")) return d;
  return "/work/shared/data";
}

// False when the data is absent (nothing printed) or cannot be read (the reason printed).
inline bool open_real_photos(RealPhotos& out) {
  const auto scan = shared_data() / "scannet" / "scene0000_00";
  const auto photos = shared_data() / "scannet" / "scene0000_00-frames";
  if (!std::filesystem::exists(scan / "scene0000_00.aggregation.json") || !std::filesystem::exists(photos / "color" / "0.jpg")) return false;
  const auto fail = [](const std::string& why) {
    std::fprintf(stderr, "# real photos: %s\n", why.c_str());
    return false;
  };
  auto table = format::read_label_table(scan / "scannet-labels.combined.tsv");
  if (!table) return fail(table.error().what());
  auto scene = format::read_scannet_import(scan, {&*table, true});
  if (!scene) return fail(scene.error().what());
  out.folder = std::filesystem::temp_directory_path() / ("scenemark_real_photos_" + std::to_string(::getpid()));
  std::filesystem::create_directories(out.folder);
  auto store = format::create_document(out.folder / "s.smk", *scene, {"bench", 0, "Import", ""});
  if (!store) return fail(store.error().what());
  auto intrinsics = format::read_intrinsics(photos / "intrinsic" / "intrinsic_color.txt", {{}, {}, {}, {}, 1296u, 968u});
  if (!intrinsics) return fail(intrinsics.error().what());
  auto trajectory = format::read_trajectory(photos / "pose", format::TrajectoryFormat::scannet);
  if (!trajectory) return fail(trajectory.error().what());
  auto added = store->edit({"bench", 0, "Add frames", ""}, [&](ops::ChangeBuilder& b) -> Status {
    for (const auto& f : trajectory->frames) {
      model::Frame frame;
      frame.intrinsics = *intrinsics;
      frame.camera_to_world = f.camera_to_world;
      frame.color_image = "color/" + std::to_string(f.index) + ".jpg";
      auto id = b.add_frame(std::move(frame));
      if (!id) return id.error();
    }
    return {};
  });
  if (!added) return fail(added.error().what());
  out.store = std::move(*store);
  out.images = photos;
  return true;
}

}  // namespace sm::bench
