#pragma once
// A SceneNN scene folder ↔ a document (spec/interop.md, IO-40 …): `<id>.ply` (mesh with a
// per-vertex `label`, the annotation id), `<id>.xml` (one <label> element per object: id,
// nyu_class, text, aabbox, obbox = centre, dimensions, quaternion x y z w), `trajectory.log`
// (camera-to-world), and 2D label PNGs packed into four 8-bit channels (export, with masks).

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "format/annotation_import.hpp"
#include "format/label_table.hpp"
#include "model/document.hpp"

namespace sm::format {

struct ScenennObject {
  std::uint32_t id = 0;
  std::string nyu_class, text;
  std::size_t line = 0;  // of the element, for messages
};

struct ScenennXml {
  std::vector<ScenennObject> objects;
  std::vector<std::string> warnings;
};

// Parses `<id>.xml`; a document that is not XML, or a <label> without a valid id, is a
// corrupt_data error naming `source` and the line.
Result<ScenennXml> parse_scenenn_xml(std::string_view text, const std::string& source);

struct ScenennImport {
  std::string scene;
  std::shared_ptr<const model::Mesh> mesh;
  ImportedAnnotation annotation;
  std::vector<std::string> warnings;
};

// Reads `dir`; ScanNet ids of labels come from `table` when given, else the built-in table.
// With `camera`, trajectory.log becomes frames and label/<i>.png their masks; without, a
// trajectory.log is reported as not read (SceneNN keeps its camera outside the scene folder).
Result<ScenennImport> read_scenenn_scene(const std::filesystem::path& dir, const LabelTable* table,
                                         const std::optional<model::Intrinsics>& camera = {});

struct ScenennExportOptions {
  std::string scene;  // the file names' id; empty: metadata scene_id, else "scene"
  bool overwrite = false;
};

struct ScenennExportReport {
  std::string scene;
  std::size_t objects = 0, frames = 0, masks = 0;
  std::vector<std::string> warnings;
};

Result<ScenennExportReport> write_scenenn_scene(const std::filesystem::path& dir, const model::Document& doc,
                                                const ScenennExportOptions& options);

// The oriented box of points (principal axes, right-handed): centre, dimensions along the box
// axes, rotation box → world as a quaternion x y z w. What SceneNN's obbox holds.
struct OrientedBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), dimensions = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion_xyzw{0, 0, 0, 1};
};
OrientedBox oriented_box(const std::vector<Eigen::Vector3d>& points);

}  // namespace sm::format
