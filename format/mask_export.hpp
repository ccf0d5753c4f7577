#pragma once
// Per-frame 2D masks as label images (spec/frames2d.md FR2D-40, spec/interop.md IO-24, IO-45):
// ScanNet's label/<i>.png (16-bit ScanNet label id) and instance/<i>.png (8-bit objectId + 1),
// or SceneNN's label/<i>.png (object id packed into 4 channels), i = the frame's position in
// capture order. `export masks` writes them alone, `export scannet` inside its scan folder.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "format/label_table.hpp"
#include "format/scannet_kept.hpp"  // export_object_ids: the objects an export numbers
#include "format/warning_list.hpp"
#include "model/document.hpp"

namespace sm::format {

// The classes a label exports with: its own, else the table's by name, else the built-in table's.
struct LabelClasses {
  std::optional<int> nyu40, scannet;
};
LabelClasses label_classes(const model::Label& label, const LabelTable* table);

// label/ and instance/ images of every frame with a mask into `out` (which exists). Returns the
// number of frames written.
Result<std::size_t> write_scannet_masks(const std::filesystem::path& out, const model::Document& doc,
                                        const std::map<model::RegionId, std::int64_t>& object_of,
                                        const LabelTable* table, WarningList& warnings);
// label/ images, SceneNN packing of objectId + 1 (0 = none).
Result<std::size_t> write_scenenn_masks(const std::filesystem::path& out, const model::Document& doc,
                                        const std::map<model::RegionId, std::int64_t>& object_of);

enum class MaskPacking { scannet, scenenn };
struct MaskExportOptions {
  MaskPacking packing = MaskPacking::scannet;
  const LabelTable* table = nullptr;
  bool overwrite = false;
};
struct MaskExportReport {
  std::size_t frames = 0, objects = 0;
  std::vector<std::string> warnings;
};
// The folder `dir` with the images alone, written whole or not at all (as IO-25).
Result<MaskExportReport> write_mask_folder(const std::filesystem::path& dir, const model::Document& doc,
                                           const MaskExportOptions& options);

}  // namespace sm::format
