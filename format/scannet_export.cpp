// Document → ScanNet scan folder (spec/interop.md, IO-20 … IO-26).
#include <algorithm>
#include <map>

#include "format/camera_poses.hpp"
#include "format/image_io.hpp"
#include "format/label_png.hpp"
#include "format/labelled_ply.hpp"
#include "format/mesh_io.hpp"
#include "format/scannet_files.hpp"
#include "format/scannet_interop.hpp"
#include "format/scannet_names.hpp"
#include "format/staged_folder.hpp"
#include "format/warning_list.hpp"
#include "ops/scannet_categories.hpp"

namespace sm::format {

using namespace scannet_names;

namespace {

struct ExportClasses {
  std::optional<int> nyu40, scannet;
};

ExportClasses classes_of(const model::Label& label, const LabelTable* table) {
  ExportClasses c{label.nyu40_id, label.scannet_id};
  if (c.nyu40 && c.scannet) return c;
  if (table)
    if (const auto* row = table->find(label.name)) {
      if (!c.nyu40) c.nyu40 = row->nyu40_id;
      if (!c.scannet) c.scannet = row->scannet_id;
    }
  if (const auto builtin = ops::scannet_category(label.name)) {
    if (!c.nyu40) c.nyu40 = builtin->nyu40_id;
    if (!c.scannet) c.scannet = builtin->scannet_id;
  }
  return c;
}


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

  // One segGroup per labelled region, ordered by the region's smallest vertex (ids are not
  // stable across imports, vertices are), numbered 0 … n-1 in id and objectId (IO-22).
  std::vector<std::pair<model::VertexIndex, model::RegionId>> labelled;
  for (const auto& [id, entry] : doc.regions()) {
    if (entry.annotation.label == model::LabelId::none || entry.supervertices.empty()) continue;
    model::VertexIndex first = kNone;
    for (const auto s : entry.supervertices) first = std::min(first, seg.vertices_of(s).front());
    labelled.emplace_back(first, id);
  }
  std::sort(labelled.begin(), labelled.end());
  ScannetAggregation aggregation;
  aggregation.scene_id = report.scene;
  aggregation.app_id = kept && !meta(kScannetAppIdKey).empty() ? meta(kScannetAppIdKey) : "scenemark";
  aggregation.segments_file = report.scene + kSegsSuffix;
  std::map<model::RegionId, std::int64_t> object_of;
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    const auto& entry = *doc.region(labelled[i].second);
    ScannetSegGroup group;
    group.id = static_cast<std::int64_t>(i);
    group.object_id = static_cast<std::int64_t>(i);
    group.label = doc.label(entry.annotation.label)->name;
    for (const auto s : entry.supervertices) group.segments.push_back(ids[s]);
    std::sort(group.segments.begin(), group.segments.end());
    object_of[labelled[i].second] = group.id;
    aggregation.groups.push_back(std::move(group));
  }
  report.groups = aggregation.groups.size();

  // labels.ply: per vertex the NYU40 id (or the label map id, IO-23), coloured with the palette.
  const LabelsPlyIds mode = options.labels_ply ? *options.labels_ply
                            : meta(kScannetLabelsPlyKey) == to_string(LabelsPlyIds::scannet_id) ? LabelsPlyIds::scannet_id
                                                                         : LabelsPlyIds::nyu40;
  std::map<model::LabelId, ExportClasses> classes;
  for (const auto& [id, label] : doc.labels()) {
    classes[id] = classes_of(label, options.table);
    const auto& c = classes[id];
    if (!(mode == LabelsPlyIds::nyu40 ? c.nyu40 : c.scannet))
      warnings.add("label without class", "label " + in_quotes(label.name) + " has no " +
                                              (mode == LabelsPlyIds::nyu40 ? "NYU40 class" : "ScanNet label id") +
                                              "; its vertices get 0 in labels.ply (pass --tsv with a table that has it)");
  }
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
      color_of_sv[s] = {rgb[0], rgb[1], rgb[2]};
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
    if (doc.masks().empty()) return {};
    // 2D: label/<i>.png 16-bit ScanNet label id, instance/<i>.png 8-bit objectId + 1, 0 = none,
    // i = the frame's position in capture order (IO-24).
    std::filesystem::create_directories(out / "label");
    std::filesystem::create_directories(out / "instance");
    for (const auto& [frame, mask] : doc.masks()) {
      const std::size_t position = *doc.frame_position(frame);
      const auto pixels = mask.to_pixels();
      std::vector<std::uint16_t> label(pixels.size(), 0);
      std::vector<std::uint8_t> instance(pixels.size(), 0);
      for (std::size_t p = 0; p < pixels.size(); ++p) {
        const auto object = object_of.find(pixels[p]);
        if (object == object_of.end()) continue;  // void, stale, or an unlabelled region
        const auto& c = classes[doc.region(pixels[p])->annotation.label];
        label[p] = static_cast<std::uint16_t>(std::min(c.scannet.value_or(0), 0xFFFF));
        if (object->second < 254) instance[p] = static_cast<std::uint8_t>(object->second + 1);
        else warnings.add("instance beyond 254", "frame " + std::to_string(position) + ": segGroup " + std::to_string(object->second) +
                                                     " is beyond the 254 objects an 8-bit instance PNG holds; written as 0");
      }
      const std::string name = std::to_string(position) + ".png";
      SM_TRY(write_png16(out / "label" / name, static_cast<int>(mask.width()), static_cast<int>(mask.height()), label));
      SM_TRY(write_png8(out / "instance" / name, static_cast<int>(mask.width()), static_cast<int>(mask.height()), instance));
      ++report.frames;
    }
    return {};
  });
  if (!written) return written.error();
  report.warnings = warnings.take();
  return report;
}


}  // namespace sm::format
