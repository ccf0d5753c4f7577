// Document → ScanNet scan folder (spec/interop.md, IO-20 … IO-26).
#include <algorithm>
#include <map>

#include "format/camera_poses.hpp"
#include "format/image_io.hpp"
#include "format/label_png.hpp"
#include "format/mask_export.hpp"
#include "format/labelled_ply.hpp"
#include "format/mesh_io.hpp"
#include "format/scannet_files.hpp"
#include "format/scannet_interop.hpp"
#include "format/scannet_kept.hpp"
#include "format/scannet_names.hpp"
#include "format/staged_folder.hpp"
#include "format/warning_list.hpp"
#include "ops/scannet_categories.hpp"

namespace sm::format {

using namespace scannet_names;

namespace {

using ExportClasses = LabelClasses;

}  // namespace

Result<ScannetExportReport> write_scannet_scene(const std::filesystem::path& dir, const model::Document& doc,
                                                const ScannetExportOptions& options) {
  if (!doc.is_segmented())
    return Error(ErrorCode::precondition, "the document has no supervertices to write as ScanNet segments (segment it first)");
  ScannetExportReport report;
  WarningList warnings;
  const auto& metadata = doc.metadata();
  const auto meta = [&](const char* key) {
    const auto it = metadata.find(key);
    return it == metadata.end() ? std::string() : it->second;
  };
  report.scene = !options.scene.empty() ? options.scene : !meta(kSceneIdKey).empty() ? meta(kSceneIdKey) : "scene";
  if (report.scene.find('/') != std::string::npos || report.scene.starts_with("."))
    return Error(ErrorCode::invalid_argument, "the scene name " + in_quotes(report.scene) + " cannot name files");

  // Segment ids: the ones the document was imported with, while its segmentation is unchanged;
  // else each supervertex's smallest vertex index, a member vertex as ScanNet's roots are (IO-21).
  const auto& seg = *doc.segmentation();
  std::vector<std::int64_t> ids;
  const bool kept = [&] {
    auto k = kept_source_ids(doc, kScannetSegmentIdsKey);
    if (k) ids = std::move(*k);
    return k.has_value();
  }();
  if (!kept) {
    ids.resize(seg.supervertex_count());
    for (std::size_t s = 0; s < ids.size(); ++s) ids[s] = seg.vertices_of(static_cast<model::SupervertexIndex>(s)).front();
  }
  const std::size_t nv = doc.mesh().vertex_count();
  model::HugeVector<std::int64_t> seg_indices(nv);
  const auto sv_of = seg.supervertex_of_vertex();
  for (std::size_t v = 0; v < nv; ++v) seg_indices[v] = ids[sv_of[v]];
  report.segments = ids.size();

  // One segGroup per labelled region, in objectId order: a group whose vertices are an imported
  // one's keeps its id and objectId, new ones are numbered on in the order of their smallest
  // vertex (ids are not stable across imports, vertices are; IO-8, IO-22).
  const auto objects = export_objects(doc);
  std::map<model::RegionId, std::int64_t> object_of;
  std::vector<std::pair<ExportObject, model::RegionId>> labelled;
  for (const auto& [region, object] : objects) {
    object_of[region] = object.object_id;
    labelled.emplace_back(object, region);
  }
  std::sort(labelled.begin(), labelled.end(), [](const auto& a, const auto& b) { return a.first.object_id < b.first.object_id; });
  ScannetAggregation aggregation;
  aggregation.scene_id = report.scene;
  aggregation.app_id = kept && !meta(kScannetAppIdKey).empty() ? meta(kScannetAppIdKey) : "scenemark";
  aggregation.segments_file = report.scene + kSegsSuffix;
  for (const auto& [numbers, region] : labelled) {
    const auto& entry = *doc.region(region);
    ScannetSegGroup group;
    group.id = numbers.group_id;
    group.object_id = numbers.object_id;
    group.label = doc.label(entry.annotation.label)->name;
    for (const auto s : entry.supervertices) group.segments.push_back(ids[s]);
    std::sort(group.segments.begin(), group.segments.end());
    aggregation.groups.push_back(std::move(group));
  }
  report.groups = aggregation.groups.size();

  // labels.ply: per vertex the NYU40 id (or the label map id, IO-23), coloured with the palette.
  const LabelsPlyIds mode = options.labels_ply ? *options.labels_ply
                            : meta(kScannetLabelsPlyKey) == to_string(LabelsPlyIds::scannet_id) ? LabelsPlyIds::scannet_id
                                                                         : LabelsPlyIds::nyu40;
  std::map<model::LabelId, ExportClasses> classes;
  for (const auto& [id, label] : doc.labels()) {
    classes[id] = label_classes(label, options.table);
    const auto& c = classes[id];
    if (!(mode == LabelsPlyIds::nyu40 ? c.nyu40 : c.scannet))
      warnings.add("label without class", "label " + in_quotes(label.name) + " has no " +
                                              (mode == LabelsPlyIds::nyu40 ? "NYU40 class" : "ScanNet label id") +
                                              "; its vertices get 0 in labels.ply (pass --tsv with a table that has it)");
  }
  // Colours: the imported labels.ply's for the label values it had (IO-27), else the palette's.
  const auto file_palette = decode_palette(meta(kScannetLabelsPlyPaletteKey));
  std::vector<std::uint32_t> vertex_labels(nv, 0);
  std::vector<model::Rgb8> colors(nv);
  {
    std::vector<std::uint32_t> value_of_sv(seg.supervertex_count(), 0);
    std::vector<model::Rgb8> color_of_sv(seg.supervertex_count());
    for (std::size_t s = 0; s < value_of_sv.size(); ++s) {
      const model::LabelId l = doc.region(doc.region_of(static_cast<model::SupervertexIndex>(s)))->annotation.label;
      const ExportClasses c = l == model::LabelId::none ? ExportClasses{0, 0} : classes[l];
      value_of_sv[s] = static_cast<std::uint32_t>((mode == LabelsPlyIds::nyu40 ? c.nyu40 : c.scannet).value_or(0));
      const auto rgb = ops::nyu40_color(c.nyu40.value_or(0));
      const auto from_file = file_palette.find(value_of_sv[s]);
      color_of_sv[s] = from_file != file_palette.end() ? from_file->second : model::Rgb8{rgb[0], rgb[1], rgb[2]};
    }
    for (std::size_t v = 0; v < nv; ++v) {
      vertex_labels[v] = value_of_sv[sv_of[v]];
      colors[v] = color_of_sv[sv_of[v]];
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (vertex_labels[v] > 0xFFFF)
      return Error(ErrorCode::invalid_argument, "vertex " + std::to_string(v) + " would get the label id " +
                                                    std::to_string(vertex_labels[v]) + ", beyond labels.ply's ushort");

  Status written = write_folder_atomically(dir, options.overwrite, [&](const std::filesystem::path& out) -> Status {
    SM_TRY(write_ply(out / (report.scene + kMeshSuffix), doc.mesh()));
    SM_TRY(write_scannet_segs(out / (report.scene + kSegsSuffix), kept ? meta(kScannetParamsKey) : "", report.scene, seg_indices));
    SM_TRY(write_scannet_aggregation(out / (report.scene + kAggregationSuffix), aggregation));
    SM_TRY(write_labelled_ply(out / (report.scene + kLabelsSuffix), doc.mesh(), colors, vertex_labels));
    if (!doc.frames().empty()) {
      // Frames as SensReader exports them: pose/<i>.txt and the colour camera in <scene>.txt (IO-26).
      std::filesystem::create_directories(out / "pose");
      const auto& frames = doc.frames();
      for (std::size_t i = 0; i < frames.size(); ++i) {
        SM_TRY(write_scannet_pose(out / "pose" / (std::to_string(i) + ".txt"), frames[i].camera_to_world));
        if (!(frames[i].intrinsics == frames[0].intrinsics))
          warnings.add("intrinsics", "frame " + std::to_string(i) + " has another camera than frame 0; " + report.scene +
                                         ".txt holds frame 0's");
      }
      SM_TRY(write_scannet_scan_info(out / (report.scene + ".txt"), frames[0].intrinsics, frames.size()));
      report.poses = frames.size();
    }
    // 2D: label/<i>.png and instance/<i>.png of every frame with a mask (IO-24).
    auto frames = write_scannet_masks(out, doc, object_of, options.table, warnings);
    if (!frames) return frames.error();
    report.frames = *frames;
    return {};
  });
  if (!written) return written.error();
  report.warnings = warnings.take();
  return report;
}


}  // namespace sm::format
