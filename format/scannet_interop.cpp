#include "format/scannet_interop.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "format/camera_poses.hpp"
#include "format/image_io.hpp"
#include "format/label_png.hpp"
#include "format/labelled_ply.hpp"
#include "format/mesh_io.hpp"
#include "format/scannet_files.hpp"
#include "format/staged_folder.hpp"
#include "format/warning_list.hpp"
#include "ops/scannet_categories.hpp"

namespace sm::format {

namespace {

constexpr const char* kMeshSuffix = "_vh_clean_2.ply";
constexpr const char* kSegsSuffix = "_vh_clean_2.0.010000.segs.json";
constexpr const char* kAggregationSuffix = ".aggregation.json";
constexpr const char* kLabelsSuffix = "_vh_clean_2.labels.ply";
constexpr std::uint32_t kNone = 0xFFFFFFFFu;

std::string file_name(const std::filesystem::path& p) { return p.filename().string(); }
// How messages name a file: as the user gave its folder.
std::string shown(const std::filesystem::path& p) { return p.string(); }

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

// ---- import ----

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

struct LabelClasses {
  std::optional<int> nyu40, scannet;
};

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
// rows); only reported, as export numbers groups afresh (IO-8).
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
                                     "read as 1-based, and export writes 0-based objectIds");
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
Result<std::optional<LabelsPlyIds>> cross_check_labels_ply(const std::filesystem::path& path,
                                                            const ImportedAnnotation& a,
                                                            std::span<const std::optional<std::size_t>> label_of_sv,
                                                            WarningList& warnings) {
  auto labels = read_ply_vertex_labels(path);
  if (!labels) return labels.error();
  const std::size_t nv = a.supervertex_of_vertex.size();
  const std::string file = shown(path);
  if (labels->size() != nv) {
    warnings.add("labels.ply", file + ": has " + std::to_string(labels->size()) + " vertices, the mesh " +
                                   std::to_string(nv) + "; not cross-checked");
    return std::optional<LabelsPlyIds>();
  }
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
  if (nyu40.mismatches == 0) return std::optional(LabelsPlyIds::nyu40);
  if (scannet.mismatches == 0) {
    warnings.add("labels.ply", file + ": vertex labels are the label map's ids (its id column), not NYU40 ids; all " +
                                   std::to_string(scannet.compared) + " agree with the aggregation; export writes the same");
    return std::optional(LabelsPlyIds::scannet_id);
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
  return std::optional(nyu ? LabelsPlyIds::nyu40 : LabelsPlyIds::scannet_id);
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

const char* to_string(LabelsPlyIds ids) { return ids == LabelsPlyIds::nyu40 ? "nyu40" : "scannet_id"; }

// ---- export ----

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
      region_of_object.emplace(group.object_id.value_or(static_cast<std::int64_t>(g)), static_cast<std::uint32_t>(a.regions.size()));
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
  if (files->labels_ply) {
    auto checked = cross_check_labels_ply(*files->labels_ply, a, label_of_sv, warnings);
    if (!checked) return checked.error();
    labels_ply = *checked;
  }

  a.metadata.emplace_back("source", "ScanNet " + files->scene);
  a.metadata.emplace_back(kSceneIdKey, files->scene);
  if (!segs->params_json.empty()) a.metadata.emplace_back(kScannetParamsKey, segs->params_json);
  if (!app_id.empty()) a.metadata.emplace_back(kScannetAppIdKey, app_id);
  if (labels_ply) a.metadata.emplace_back(kScannetLabelsPlyKey, to_string(*labels_ply));
  a.source_ids_key = kScannetSegmentIdsKey;
  a.source_ids = std::move(dense.ids);
  out.warnings = warnings.take();
  return out;
}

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
                            : meta(kScannetLabelsPlyKey) == "scannet_id" ? LabelsPlyIds::scannet_id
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
