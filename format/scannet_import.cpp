// ScanNet scan folder → document (spec/interop.md, IO-1 … IO-13).
#include <algorithm>
#include <map>

#include "format/camera_poses.hpp"
#include "format/label_png.hpp"
#include "format/labelled_ply.hpp"
#include "format/mesh_io.hpp"
#include "format/scannet_files.hpp"
#include "format/scannet_interop.hpp"
#include "format/scannet_kept.hpp"
#include "format/scannet_names.hpp"
#include "format/warning_list.hpp"
#include "ops/scannet_categories.hpp"

namespace sm::format {

using namespace scannet_names;

namespace {

// Segment ids are arbitrary integers (ScanNet writes union-find roots, which are vertex
// indices): dense supervertex indices follow the ids in ascending order (IO-3).
struct DenseSegments {
  model::HugeVector<model::SupervertexIndex> supervertex_of_vertex;
  std::vector<std::int64_t> ids;  // dense index → segment id, ascending

  std::optional<model::SupervertexIndex> find(std::int64_t id) const {
    const auto it = std::lower_bound(ids.begin(), ids.end(), id);
    if (it == ids.end() || *it != id) return std::nullopt;
    return static_cast<model::SupervertexIndex>(it - ids.begin());
  }
};

DenseSegments densify(std::span<const std::int64_t> seg_indices) {
  DenseSegments out;
  out.supervertex_of_vertex.resize(seg_indices.size());
  if (seg_indices.empty()) return out;
  const auto [lo, hi] = std::minmax_element(seg_indices.begin(), seg_indices.end());
  if (*lo >= 0 && static_cast<std::uint64_t>(*hi) < 4 * seg_indices.size() + 1024) {
    // Ids within a few times the vertex count (ScanNet's always are): one table lookup each.
    std::vector<std::uint32_t> dense(static_cast<std::size_t>(*hi) + 1, kNone);
    for (const auto id : seg_indices) dense[static_cast<std::size_t>(id)] = 0;
    for (std::size_t id = 0; id < dense.size(); ++id)
      if (dense[id] == 0) {
        dense[id] = static_cast<std::uint32_t>(out.ids.size());
        out.ids.push_back(static_cast<std::int64_t>(id));
      }
    for (std::size_t v = 0; v < seg_indices.size(); ++v) out.supervertex_of_vertex[v] = dense[static_cast<std::size_t>(seg_indices[v])];
    return out;
  }
  out.ids.assign(seg_indices.begin(), seg_indices.end());
  std::sort(out.ids.begin(), out.ids.end());
  out.ids.erase(std::unique(out.ids.begin(), out.ids.end()), out.ids.end());
  for (std::size_t v = 0; v < seg_indices.size(); ++v) out.supervertex_of_vertex[v] = *out.find(seg_indices[v]);
  return out;
}

// A sceneId that is the scene's after dropping a leading '/', a prefix or a suffix
// ("/scannet_scene0000_00_vh_clean_2", "scannet.scene0000_00") is read as the scene's (IO-9).
void check_scene_id(const std::string& scene_id, const std::string& scene, const std::filesystem::path& path,
                    WarningList& warnings) {
  if (scene_id == scene) return;
  const std::string where = shown(path) + ": sceneId: ";
  if (scene_id.empty()) warnings.add("sceneId", where + "is absent; the folder's scene " + in_quotes(scene) + " is used");
  else if (scene_id.find(scene) != std::string::npos)
    warnings.add("sceneId", where + in_quotes(scene_id) + " carries more than the scene id (a leading '/', a prefix or a "
                                    "suffix); read as " + in_quotes(scene));
  else
    warnings.add("sceneId", where + in_quotes(scene_id) + " differs from the folder's scene " + in_quotes(scene) +
                                "; the folder's is used");
}

// Label text → classes through the TSV (a label missing from it is an error, IO-6) or the
// built-in table (a warning).
class LabelResolver {
 public:
  LabelResolver(const ScannetImportOptions& options, const std::filesystem::path& aggregation, WarningList& warnings)
      : table_(options.table), allow_unknown_(options.allow_unknown_labels), aggregation_(aggregation), warnings_(warnings) {}

  Result<std::size_t> label_index(const std::string& text, const std::string& entry, std::vector<ImportedLabel>& labels) {
    if (const auto it = index_.find(text); it != index_.end()) return it->second;
    ImportedLabel label{text, std::nullopt, std::nullopt};
    if (table_) {
      const LabelTableRow* row = table_->find(text);
      if (!row && !allow_unknown_)
        return Error(ErrorCode::not_found,
                     "the label " + in_quotes(text) + " is not in the label table (pass a table that has it, or "
                     "--allow-unknown-labels to import it without class ids)",
                     shown(aggregation_) + ": " + entry + ".label");
      if (row) {
        label.nyu40_id = row->nyu40_id;
        label.scannet_id = row->scannet_id;
      } else {
        warnings_.add("unknown label", shown(aggregation_) + ": " + entry + ".label: " + in_quotes(text) +
                                           " is not in the label table; imported without NYU40 and ScanNet ids");
      }
    } else if (const auto c = ops::scannet_category(text)) {
      label.nyu40_id = c->nyu40_id;
      label.scannet_id = c->scannet_id;
    } else {
      warnings_.add("unknown label", shown(aggregation_) + ": " + entry + ".label: " + in_quotes(text) +
                                         " is not in the built-in table; imported without NYU40 and ScanNet ids "
                                         "(pass --tsv with ScanNet's label map)");
    }
    index_[text] = labels.size();
    labels.push_back(std::move(label));
    return labels.size() - 1;
  }

 private:
  const LabelTable* table_;
  bool allow_unknown_;
  std::filesystem::path aggregation_;
  WarningList& warnings_;
  std::map<std::string, std::size_t> index_;
};

// How ScanNet numbered its objects: 0-based (Aggregation.h) or 1-based (the web tool's newer
// rows); only reported: export keeps each group's numbers (IO-8).
void check_object_ids(const ScannetAggregation& aggregation, const std::filesystem::path& path, WarningList& warnings) {
  std::vector<std::int64_t> ids;
  for (const auto& g : aggregation.groups)
    if (g.object_id) ids.push_back(*g.object_id);
  if (ids.empty()) return;
  std::sort(ids.begin(), ids.end());
  const bool distinct = std::adjacent_find(ids.begin(), ids.end()) == ids.end();
  const std::string where = shown(path) + ": segGroups[].objectId: ";
  if (ids.size() < aggregation.groups.size())
    warnings.add("objectId", where + std::to_string(aggregation.groups.size() - ids.size()) + " groups have none");
  if (!distinct) warnings.add("objectId", where + "some groups share an objectId");
  else if (ids.front() == 1)
    warnings.add("objectId", where + "counts from 1 (as the ScanNet web tool writes newer annotations), not from 0; "
                                     "read as 1-based, and export keeps them");
  else if (ids.front() != 0)
    warnings.add("objectId", where + "starts at " + std::to_string(ids.front()) + ", neither 0 nor 1");
}

struct Grouping {
  std::vector<std::uint32_t> owner;  // per supervertex: index into the aggregation's groups, kNone
  std::vector<bool> repeat;          // per group: skipped as a repeat of an earlier one
};

Result<Grouping> group_segments(const ScannetAggregation& aggregation, const DenseSegments& segments,
                                const std::filesystem::path& path, const std::filesystem::path& segs_path,
                                WarningList& warnings) {
  Grouping out;
  out.owner.assign(segments.ids.size(), kNone);
  out.repeat.assign(aggregation.groups.size(), false);
  std::map<std::pair<std::string, std::vector<std::int64_t>>, std::size_t> seen;
  std::map<std::int64_t, std::size_t> group_of_id;
  const std::string file = shown(path);
  for (std::size_t g = 0; g < aggregation.groups.size(); ++g) {
    const auto& group = aggregation.groups[g];
    const std::string entry = "segGroups[" + std::to_string(g) + "]";
    const std::string name = file + ": " + entry + " (id " + std::to_string(group.id) + ", " + in_quotes(group.label) + ")";
    std::vector<std::int64_t> sorted = group.segments;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      warnings.add("segment listed twice", name + " lists a segment more than once");
      sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    }
    const auto [first, fresh] = seen.emplace(std::pair{group.label, sorted}, g);
    if (!fresh) {
      warnings.add("repeated segGroup", name + " repeats segGroups[" + std::to_string(first->second) +
                                            "] (same label and segments); the repeat is skipped");
      out.repeat[g] = true;
      continue;
    }
    if (const auto [other, unique] = group_of_id.emplace(group.id, g); !unique)
      warnings.add("repeated id", name + " has the id of segGroups[" + std::to_string(other->second) + "]");
    for (std::size_t k = 0; k < group.segments.size(); ++k) {
      const auto s = segments.find(group.segments[k]);
      if (!s)
        return Error(ErrorCode::corrupt_data,
                     "names segment " + std::to_string(group.segments[k]) + ", which " + file_name(segs_path) + " does not have",
                     file + ": " + entry + ".segments[" + std::to_string(k) + "]");
      std::uint32_t& owner = out.owner[*s];
      if (owner != kNone && owner != g)
        warnings.add("segment in two groups", name + ": segment " + std::to_string(group.segments[k]) + " is also in segGroups[" +
                                                  std::to_string(owner) + "] (" + in_quotes(aggregation.groups[owner].label) +
                                                  "); the later group gets it, as in ScanNet's scripts");
      owner = static_cast<std::uint32_t>(g);
    }
  }
  return out;
}

// Compares labels.ply with what the aggregation says, under both conventions seen in real files
// (NYU40 ids as documented, the label map's id column as in scene0000_00), and keeps the one
// that matches for export (IO-10).
struct LabelsPlyCheck {
  std::optional<LabelsPlyIds> ids;  // the convention that agrees, if one does
  std::string palette;              // the file's colour per label value (IO-27), encoded
};

Result<LabelsPlyCheck> cross_check_labels_ply(const std::filesystem::path& path, const ImportedAnnotation& a,
                                              std::span<const std::optional<std::size_t>> label_of_sv,
                                              WarningList& warnings) {
  auto labels = read_ply_vertex_labels(path);
  if (!labels) return labels.error();
  const std::size_t nv = a.supervertex_of_vertex.size();
  const std::string file = shown(path);
  if (labels->size() != nv) {
    warnings.add("labels.ply", file + ": has " + std::to_string(labels->size()) + " vertices, the mesh " +
                                   std::to_string(nv) + "; not cross-checked");
    return LabelsPlyCheck{};
  }
  LabelsPlyCheck out;
  auto mesh = read_ply(path);
  if (!mesh) return mesh.error();
  if (mesh->colors.size() == nv) out.palette = encode_palette(*labels, mesh->colors);
  struct Tally {
    std::size_t mismatches = 0, compared = 0;
    std::optional<std::size_t> first;
  } nyu40, scannet;
  for (std::size_t v = 0; v < nv; ++v) {
    const auto& l = label_of_sv[a.supervertex_of_vertex[v]];
    const std::optional<int> expect_nyu40 = l ? a.labels[*l].nyu40_id : std::optional<int>(0);
    const std::optional<int> expect_scannet = l ? a.labels[*l].scannet_id : std::optional<int>(0);
    const auto tally = [&](Tally& t, std::optional<int> expected) {
      if (!expected) return;
      ++t.compared;
      if (static_cast<std::int64_t>((*labels)[v]) == *expected) return;
      if (!t.first) t.first = v;
      ++t.mismatches;
    };
    tally(nyu40, expect_nyu40);
    tally(scannet, expect_scannet);
  }
  if (nyu40.mismatches == 0) {
    out.ids = LabelsPlyIds::nyu40;
    return out;
  }
  if (scannet.mismatches == 0) {
    warnings.add("labels.ply", file + ": vertex labels are the label map's ids (its id column), not NYU40 ids; all " +
                                   std::to_string(scannet.compared) + " agree with the aggregation; export writes the same");
    out.ids = LabelsPlyIds::scannet_id;
    return out;
  }
  const bool nyu = nyu40.mismatches <= scannet.mismatches;
  const Tally& best = nyu ? nyu40 : scannet;
  const std::size_t v = *best.first;
  const auto& l = label_of_sv[a.supervertex_of_vertex[v]];
  warnings.add("labels.ply", file + ": " + std::to_string(best.mismatches) + " of " + std::to_string(best.compared) +
                                 " vertices disagree with the aggregation read as " + (nyu ? "NYU40 ids" : "label map ids") +
                                 " (first: vertex " + std::to_string(v) + " has " + std::to_string((*labels)[v]) +
                                 ", the aggregation says " + (l ? in_quotes(a.labels[*l].name) : std::string("unlabelled")) +
                                 "); the aggregation is used");
  out.ids = nyu ? LabelsPlyIds::nyu40 : LabelsPlyIds::scannet_id;
  return out;
}

// Frames from ScanNet's SensReader export: pose/<n>.txt with the colour camera of <scene>.txt,
// and instance/<n>.png (objectId + 1) as their masks (IO-13).
Status read_scannet_frames(const std::filesystem::path& dir, const std::string& scene,
                           const std::map<std::int64_t, std::uint32_t>& region_of_object, ImportedAnnotation& a,
                           WarningList& warnings) {
  std::error_code ec;
  const auto info = dir / (scene + ".txt");
  if (!std::filesystem::is_directory(dir / "pose", ec)) return {};
  if (!std::filesystem::exists(info, ec)) {
    warnings.add("frames", shown(dir / "pose") + ": not read: there is no " + scene + ".txt with the colour camera");
    return {};
  }
  auto trajectory = read_trajectory(dir, TrajectoryFormat::scannet);
  if (!trajectory) return trajectory.error();
  warnings.add_all(trajectory->warnings);
  auto intrinsics = read_intrinsics(info, {});
  if (!intrinsics) return intrinsics.error();
  for (const auto& pose : trajectory->frames) {
    model::Frame frame;
    frame.intrinsics = *intrinsics;
    frame.camera_to_world = pose.camera_to_world;
    a.frames.push_back(std::move(frame));
    const auto png = dir / "instance" / (std::to_string(pose.index) + ".png");
    if (!std::filesystem::exists(png, ec)) continue;
    auto image = read_png8(png);
    if (!image) return image.error();
    if (image->width != static_cast<int>(intrinsics->width) || image->height != static_cast<int>(intrinsics->height)) {
      warnings.add("instance size", shown(png) + ": is " + std::to_string(image->width) + " × " + std::to_string(image->height) +
                                        ", the colour camera " + std::to_string(intrinsics->width) + " × " +
                                        std::to_string(intrinsics->height) + "; not read");
      continue;
    }
    ImportedMask mask{a.frames.size() - 1, std::vector<std::uint32_t>(image->pixels.size(), ImportedMask::kVoid)};
    std::size_t unknown = 0;
    for (std::size_t p = 0; p < image->pixels.size(); ++p) {
      if (image->pixels[p] == 0) continue;
      const auto region = region_of_object.find(static_cast<std::int64_t>(image->pixels[p]) - 1);
      if (region == region_of_object.end()) ++unknown;
      else mask.region[p] = region->second;
    }
    if (unknown > 0)
      warnings.add("instance without object", shown(png) + ": " + std::to_string(unknown) +
                                                  " pixels name an objectId no segGroup has; read as void");
    a.masks.push_back(std::move(mask));
  }
  return {};
}


}  // namespace

const char* to_string(LabelsPlyIds ids) { return ids == LabelsPlyIds::nyu40 ? "nyu40" : "scannet_id"; }

Result<ScannetFiles> find_scannet_files(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return Error(ErrorCode::io, "cannot read the ScanNet folder " + dir.string() + ": " +
                                    (std::filesystem::exists(dir, ec) ? "not a folder" : "no such folder"));
  std::vector<std::string> meshes, segs;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with(kMeshSuffix) && !name.ends_with(kLabelsSuffix)) meshes.push_back(name);
    if (name.ends_with(".segs.json")) segs.push_back(name);
  }
  if (ec) return Error(ErrorCode::io, "cannot list " + dir.string() + ": " + ec.message());
  if (meshes.size() != 1)
    return Error(ErrorCode::not_found, meshes.empty() ? "there is no <scene>" + std::string(kMeshSuffix) + " mesh"
                                                      : "there are " + std::to_string(meshes.size()) + " *" + kMeshSuffix +
                                                            " meshes; a folder holds one scan",
                 dir.string());
  ScannetFiles files;
  const std::string& mesh = meshes.front();
  files.scene = mesh.substr(0, mesh.size() - std::string_view(kMeshSuffix).size());
  files.mesh = dir / mesh;
  const std::string segs_prefix = files.scene + "_vh_clean_2.";
  std::vector<std::string> matching;
  for (const auto& s : segs)
    if (s.starts_with(segs_prefix)) matching.push_back(s);
  const auto preferred = std::find(matching.begin(), matching.end(), files.scene + kSegsSuffix);
  if (preferred != matching.end()) files.segs = dir / *preferred;
  else if (matching.size() == 1) files.segs = dir / matching.front();
  else
    return Error(ErrorCode::not_found, matching.empty() ? "there is no " + files.scene + kSegsSuffix + " over-segmentation"
                                                        : "there are several " + segs_prefix + "*.segs.json files; keep one",
                 dir.string());
  if (std::filesystem::exists(dir / (files.scene + kAggregationSuffix), ec)) files.aggregation = dir / (files.scene + kAggregationSuffix);
  if (std::filesystem::exists(dir / (files.scene + kLabelsSuffix), ec)) files.labels_ply = dir / (files.scene + kLabelsSuffix);
  return files;
}

Result<ScannetImport> read_scannet_scene(const std::filesystem::path& dir, const ScannetImportOptions& options) {
  auto files = find_scannet_files(dir);
  if (!files) return files.error();
  WarningList warnings;

  auto data = read_ply(files->mesh);
  if (!data) return data.error();
  auto mesh = model::Mesh::create(std::move(*data));
  if (!mesh) return mesh.error().within(files->mesh.string());
  const std::size_t nv = (*mesh)->vertex_count();

  auto segs = read_scannet_segs(files->segs);
  if (!segs) return segs.error();
  warnings.add_all(segs->warnings);
  if (segs->seg_indices.size() != nv)
    return Error(ErrorCode::corrupt_data,
                 "has " + std::to_string(segs->seg_indices.size()) + " entries, but " + file_name(files->mesh) + " has " +
                     std::to_string(nv) + " vertices (is it the over-segmentation of another mesh?)",
                 files->segs.string() + ": segIndices");
  check_scene_id(segs->scene_id, files->scene, files->segs, warnings);
  DenseSegments dense = densify(segs->seg_indices);
  segs->seg_indices = {};
  // Each segment's vertex-set hash, so that export knows a group again by its vertices (IO-8).
  std::vector<std::uint64_t> segment_hash(dense.ids.size(), 0);
  for (std::size_t v = 0; v < nv; ++v) segment_hash[dense.supervertex_of_vertex[v]] += vertex_hash(static_cast<std::uint32_t>(v));
  std::vector<KeptObject> kept_objects;

  ScannetImport out;
  out.mesh = *mesh;
  ImportedAnnotation& a = out.annotation;
  std::vector<std::optional<std::size_t>> label_of_sv(dense.ids.size());
  std::vector<bool> grouped(dense.ids.size(), false);
  std::string app_id;
  std::map<std::int64_t, std::uint32_t> region_of_object;  // objectId → region, for instance PNGs
  if (files->aggregation) {
    auto aggregation = read_scannet_aggregation(*files->aggregation);
    if (!aggregation) return aggregation.error();
    warnings.add_all(aggregation->warnings);
    check_scene_id(aggregation->scene_id, files->scene, *files->aggregation, warnings);
    if (!aggregation->segments_file.empty() && aggregation->segments_file != file_name(files->segs))
      warnings.add("segmentsFile", shown(*files->aggregation) + ": segmentsFile: names " +
                                       in_quotes(aggregation->segments_file) + ", but the folder's is " +
                                       in_quotes(file_name(files->segs)) + "; the folder's is used");
    check_object_ids(*aggregation, *files->aggregation, warnings);
    app_id = aggregation->app_id;
    auto grouping = group_segments(*aggregation, dense, *files->aggregation, files->segs, warnings);
    if (!grouping) return grouping.error();
    // One region per group that still owns a segment, in the aggregation's order (IO-4).
    std::vector<std::vector<model::SupervertexIndex>> members(aggregation->groups.size());
    for (std::size_t s = 0; s < grouping->owner.size(); ++s)
      if (grouping->owner[s] != kNone) members[grouping->owner[s]].push_back(static_cast<model::SupervertexIndex>(s));
    for (std::size_t g = 0; g < members.size(); ++g)
      if (members[g].empty() && !grouping->repeat[g])
        warnings.add("empty segGroup", shown(*files->aggregation) + ": segGroups[" + std::to_string(g) +
                                           "] keeps no segment (it lists none, or later groups took them all); dropped");
    LabelResolver resolver(options, *files->aggregation, warnings);
    for (std::size_t g = 0; g < members.size(); ++g) {
      if (members[g].empty()) continue;
      const auto& group = aggregation->groups[g];
      const std::string entry = "segGroups[" + std::to_string(g) + "]";
      ImportedRegion region;
      if (group.label.empty()) {
        warnings.add("empty label", shown(*files->aggregation) + ": " + entry + " has an empty label; imported as an unlabelled region");
      } else {
        auto label = resolver.label_index(group.label, entry, a.labels);
        if (!label) return label.error();
        region.label = *label;
      }
      for (const auto s : members[g]) {
        label_of_sv[s] = region.label;
        grouped[s] = true;
      }
      const std::int64_t object_id = group.object_id.value_or(static_cast<std::int64_t>(g));
      region_of_object.emplace(object_id, static_cast<std::uint32_t>(a.regions.size()));
      if (region.label) {  // export numbers labelled regions only
        KeptObject kept{0, group.id, object_id};
        for (const auto s : members[g]) kept.vertices += segment_hash[s];
        kept_objects.push_back(kept);
      }
      region.supervertices = std::move(members[g]);
      a.regions.push_back(std::move(region));
    }
  } else {
    warnings.add("no aggregation", dir.string() + ": there is no " + files->scene + kAggregationSuffix +
                                       "; every segment becomes an unlabelled region");
  }
  // Segments in no group: one unlabelled region each (IO-5).
  for (std::size_t s = 0; s < grouped.size(); ++s)
    if (!grouped[s]) a.regions.push_back({std::nullopt, {static_cast<model::SupervertexIndex>(s)}});

  SM_TRY(read_scannet_frames(dir, files->scene, region_of_object, a, warnings));

  a.supervertex_of_vertex = std::move(dense.supervertex_of_vertex);
  std::optional<LabelsPlyIds> labels_ply;
  std::string labels_ply_palette;
  if (files->labels_ply) {
    auto checked = cross_check_labels_ply(*files->labels_ply, a, label_of_sv, warnings);
    if (!checked) return checked.error();
    labels_ply = checked->ids;
    labels_ply_palette = std::move(checked->palette);
  }

  a.metadata.emplace_back("source", "ScanNet " + files->scene);
  a.metadata.emplace_back(kSceneIdKey, files->scene);
  if (!segs->params_json.empty()) a.metadata.emplace_back(kScannetParamsKey, segs->params_json);
  if (!app_id.empty()) a.metadata.emplace_back(kScannetAppIdKey, app_id);
  if (labels_ply) a.metadata.emplace_back(kScannetLabelsPlyKey, to_string(*labels_ply));
  if (!kept_objects.empty()) a.metadata.emplace_back(kScannetObjectsKey, encode_kept_objects(kept_objects));
  if (!labels_ply_palette.empty()) a.metadata.emplace_back(kScannetLabelsPlyPaletteKey, std::move(labels_ply_palette));
  a.source_ids_key = kScannetSegmentIdsKey;
  a.source_ids = std::move(dense.ids);
  out.warnings = warnings.take();
  return out;
}

}  // namespace sm::format
