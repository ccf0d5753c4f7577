#pragma once
// The real photos of ../shared/data (scannet/scene0000_00-frames: two 1296 × 968 ScanNet colour
// frames with poses) over the real scan, as a document in a temporary folder, for the benches:
// imported and framed as `import scannet` and `frames add` do it (the commands). The
// photos are read where they are (absolute paths); nothing is copied. Empty when the data is absent.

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

inline bool open_real_photos(RealPhotos& out) {
  const auto scan = shared_data() / "scannet" / "scene0000_00";
  const auto photos = shared_data() / "scannet" / "scene0000_00-frames";
  if (!std::filesystem::exists(scan / "scene0000_00.aggregation.json") || !std::filesystem::exists(photos / "color" / "0.jpg")) return false;
  auto table = format::read_label_table(scan / "scannet-labels.combined.tsv");
  if (!table) return false;
  auto scene = format::read_scannet_import(scan, {&*table, true});
  if (!scene) return false;
  out.folder = std::filesystem::temp_directory_path() / ("scenemark_real_photos_" + std::to_string(::getpid()));
  std::filesystem::create_directories(out.folder);
  auto store = format::create_document(out.folder / "s.smk", *scene, {"bench", 0, "Import", ""});
  if (!store) return false;
  auto intrinsics = format::read_intrinsics(photos / "intrinsic" / "intrinsic_color.txt", {{}, {}, {}, {}, 1296u, 968u});
  auto trajectory = format::read_trajectory(photos / "pose", format::TrajectoryFormat::scannet);
  if (!intrinsics || !trajectory) return false;
  auto added = store->edit({"bench", 0, "Add frames", ""}, [&](ops::ChangeBuilder& b) -> Status {
    for (const auto& f : trajectory->frames) {
      model::Frame frame;
      frame.intrinsics = *intrinsics;
      frame.camera_to_world = f.camera_to_world;
      frame.color_image = (photos / "color" / (std::to_string(f.index) + ".jpg")).string();
      auto id = b.add_frame(std::move(frame));
      if (!id) return id.error();
    }
    return {};
  });
  if (!added) return false;
  out.store = std::move(*store);
  return true;
}

}  // namespace sm::bench
