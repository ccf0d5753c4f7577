#pragma once
// A ScanNet scan folder ↔ a document (spec/interop.md, IO-1 … IO-29): the mesh
// `<scene>_vh_clean_2.ply`, the over-segmentation `<scene>_vh_clean_2.0.010000.segs.json`
// (supervertices), the aggregation `<scene>.aggregation.json` (labelled regions), the
// visualisation `<scene>_vh_clean_2.labels.ply` (cross-checked on import), and per-frame 2D
// label / instance PNGs (export, when the document has masks).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "format/annotation_import.hpp"
#include "format/label_table.hpp"
#include "model/document.hpp"

namespace sm::format {

struct ScannetFiles {
  std::string scene;  // "scene0000_00"
  std::filesystem::path mesh, segs;
  std::optional<std::filesystem::path> aggregation, labels_ply;
};

// Finds a scan's files in `dir` (IO-1); the error names what is missing or ambiguous.
Result<ScannetFiles> find_scannet_files(const std::filesystem::path& dir);

struct ScannetImport {
  std::shared_ptr<const model::Mesh> mesh;
  ImportedAnnotation annotation;
  std::vector<std::string> warnings;  // each names the file and the entry
};

struct ScannetImportOptions {
  // Label classes come from `table` when given, else from the built-in table of
  // ops/scannet_categories (a label missing from that is a warning).
  const LabelTable* table = nullptr;
  // A label missing from `table` is an error, unless this makes it a warning: the label is
  // then imported without class ids (ScanNet's own tools give such labels id 0, IO-6).
  bool allow_unknown_labels = false;
};

// Reads and checks a scan. Nothing is written.
Result<ScannetImport> read_scannet_scene(const std::filesystem::path& dir, const ScannetImportOptions& options);

enum class LabelsPlyIds { nyu40, scannet_id };
// "nyu40" | "scannet_id": how metadata scannet.labels_ply_ids spells it.
const char* to_string(LabelsPlyIds ids);

struct ScannetExportOptions {
  std::string scene;                       // empty: metadata scene_id, else "scene"
  std::optional<LabelsPlyIds> labels_ply;  // empty: what import found (metadata), else nyu40
  const LabelTable* table = nullptr;       // classes of labels that carry none themselves
  bool overwrite = false;
};

struct ScannetExportReport {
  std::string scene;
  std::size_t segments = 0, groups = 0, poses = 0, frames = 0;  // frames: with 2D label images
  std::vector<std::string> warnings;
};

// Writes the folder whole or not at all (IO-20 …).
Result<ScannetExportReport> write_scannet_scene(const std::filesystem::path& dir, const model::Document& doc,
                                                const ScannetExportOptions& options);

// Metadata keys the ScanNet mapping reads and writes.
inline constexpr const char* kScannetSegmentIdsKey = "scannet.segment_ids";
inline constexpr const char* kScannetParamsKey = "scannet.params";
inline constexpr const char* kScannetAppIdKey = "scannet.app_id";
inline constexpr const char* kScannetLabelsPlyKey = "scannet.labels_ply_ids";
inline constexpr const char* kSceneIdKey = "scene_id";

}  // namespace sm::format
