#include "ops/effort.hpp"

#include <algorithm>
#include <map>
#include <unordered_map>

#include "ops/history.hpp"
#include "ops/label_set.hpp"
#include "ops/refine.hpp"

namespace sm::ops {

namespace {

constexpr std::uint32_t kNoObject = ~std::uint32_t{0};

// Object of each vertex (ops::truth_objects: the dense truth-region index, −1 = void) and each
// supervertex's majority object among its counted vertices (REF-41: most vertices, ties to the
// smaller object index; kNoObject when every vertex is void).
struct Target {
  std::vector<std::int32_t> object_of_vertex;
  std::vector<std::uint32_t> object_of_sv;
  std::vector<RegionId> truth_region;  // object → truth region id
  std::size_t objects = 0;             // objects that count (labelled ones, under the void rule)
  std::size_t counted_vertices = 0, impure_vertices = 0;
};

Target target_of(const model::Document& doc, const model::Document& truth, Unlabelled unlabelled) {
  Target t;
  t.truth_region = truth.region_ids_sorted();
  t.object_of_vertex = truth_objects(truth, unlabelled);
  for (const RegionId id : t.truth_region)
    if (unlabelled == Unlabelled::object || truth.region(id)->annotation.label != model::LabelId::none) ++t.objects;
  const auto& seg = *doc.segmentation();
  t.object_of_sv.assign(doc.supervertex_count(), kNoObject);
  std::map<std::uint32_t, std::size_t> count;
  for (std::size_t s = 0; s < doc.supervertex_count(); ++s) {
    count.clear();
    std::size_t counted = 0;
    for (const auto v : seg.vertices_of(static_cast<model::SupervertexIndex>(s)))
      if (t.object_of_vertex[v] >= 0) ++count[static_cast<std::uint32_t>(t.object_of_vertex[v])], ++counted;
    std::size_t best = 0;
    for (const auto& [o, c] : count)
      if (c > best) best = c, t.object_of_sv[s] = o;
    t.counted_vertices += counted;
    t.impure_vertices += counted - best;
  }
  return t;
}

std::vector<std::uint32_t> region_labels(const model::Document& doc) {
  std::unordered_map<RegionId, std::uint32_t> number;
  for (const RegionId id : doc.region_ids_sorted()) number.emplace(id, static_cast<std::uint32_t>(number.size()));
  std::vector<std::uint32_t> out(doc.mesh().vertex_count());
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = number.at(doc.region_of_vertex(static_cast<model::VertexIndex>(v)));
  return out;
}

// The objects of a region's supervertices with their vertex counts, largest first.
std::vector<std::pair<std::uint32_t, std::uint64_t>> objects_in(const model::Document& doc, RegionId region,
                                                                const Target& t) {
  std::map<std::uint32_t, std::uint64_t> size;
  for (const auto s : doc.region(region)->supervertices)
    if (t.object_of_sv[s] != kNoObject) size[t.object_of_sv[s]] += doc.segmentation()->size_of(s);
  std::vector<std::pair<std::uint32_t, std::uint64_t>> out(size.begin(), size.end());
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

// The largest supervertex of `object` in `region` (a stroke end an annotator would pick).
model::SupervertexIndex largest_of(const model::Document& doc, RegionId region, std::uint32_t object, const Target& t) {
  model::SupervertexIndex best = 0;
  std::uint32_t size = 0;
  for (const auto s : doc.region(region)->supervertices)
    if (t.object_of_sv[s] == object && (doc.segmentation()->size_of(s) > size ||
                                        (doc.segmentation()->size_of(s) == size && s < best)))
      best = s, size = doc.segmentation()->size_of(s);
  return best;
}

}  // namespace

Result<EffortReport> simulate_annotation(const model::Document& doc, const model::Document& truth, Unlabelled unlabelled) {
  if (doc.mesh().content_hash() != truth.mesh().content_hash())
    return Error(ErrorCode::invalid_argument, "the document and the ground truth are not over the same mesh");
  if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document is not segmented (run segment first)");
  if (!truth.is_segmented()) return Error(ErrorCode::precondition, "the ground truth is not segmented");
  const Target t = target_of(doc, truth, unlabelled);
  EffortReport report;
  report.objects = t.objects;
  report.regions_before = doc.region_count();
  report.impure_vertex_fraction =
      t.counted_vertices ? static_cast<double>(t.impure_vertices) / static_cast<double>(t.counted_vertices) : 0.0;
  report.oce_before = algo::oce(t.object_of_vertex, region_labels(doc)).oce;
  {
    std::vector<std::uint32_t> reachable(doc.mesh().vertex_count());
    for (std::size_t v = 0; v < reachable.size(); ++v)
      reachable[v] = t.object_of_sv[doc.segmentation()->supervertex_of(static_cast<model::VertexIndex>(v))];
    report.oce_reachable = algo::oce(t.object_of_vertex, reachable).oce;
  }

  History history(doc, UuidGenerator(1));
  const ChangeMeta meta{"simulated annotator", 0, "", ""};
  const Error rejected(ErrorCode::precondition, "split rejected");

  // REF-42 separate: each region holding supervertices of several objects is split along a
  // stroke between its largest object and the next when the split leaves every part pure, else
  // the next object's supervertices are extracted.
  std::vector<RegionId> work = doc.region_ids_sorted();
  while (!work.empty()) {
    const RegionId region = work.back();
    work.pop_back();
    const model::Document& now = history.current();
    if (!now.has_region(region)) continue;
    const auto objects = objects_in(now, region, t);
    if (objects.size() < 2) continue;
    ++report.split_attempts;
    SplitRequest split{largest_of(now, region, objects[0].first, t), largest_of(now, region, objects[1].first, t)};
    std::vector<RegionId> parts;
    auto tried = history.edit(meta, [&](ChangeBuilder& b) -> Status {
      auto r = split_region(b, split);
      if (!r) return r.error();
      parts = r->created;
      parts.push_back(r->region);
      for (const RegionId p : parts)
        if (objects_in(b.document(), p, t).size() > 1) return rejected;
      return {};
    });
    if (tried) {
      ++report.splits;
      continue;  // every part is pure
    }
    std::vector<model::SupervertexIndex> move;
    for (const auto s : now.region(region)->supervertices)
      if (t.object_of_sv[s] == objects[1].first) move.push_back(s);
    RegionId created = RegionId::none;
    auto extracted = history.edit(meta, [&](ChangeBuilder& b) -> Status {
      auto id = extract_supervertices(b, move);
      if (!id) return id.error();
      created = *id;
      return {};
    });
    if (!extracted) return extracted.error().within("simulated extract");
    ++report.extracts;
    work.push_back(region);  // may hold further objects
    work.push_back(created);
  }

  // REF-43 merge: the regions of each object become one (one stroke across them).
  std::map<std::uint32_t, std::vector<RegionId>> regions_of_object;
  for (const RegionId id : history.current().region_ids_sorted())
    if (const auto objects = objects_in(history.current(), id, t); !objects.empty())  // else all void
      regions_of_object[objects[0].first].push_back(id);
  for (const auto& entry : regions_of_object) {
    const std::vector<RegionId>& regions = entry.second;  // named: a structured binding cannot be captured (clang)
    if (regions.size() < 2) continue;
    auto merged = history.edit(meta, [&](ChangeBuilder& b) -> Status {
      auto r = merge_regions(b, regions);
      return r ? Status{} : Status{r.error()};
    });
    if (!merged) return merged.error().within("simulated merge");
    ++report.merges;
  }

  // REF-44 label: the labels the document lacks are created first, all with one `labels import`
  // of the truth's label set (as an annotator loads the dataset's label table once); then each
  // object's region gets the truth's label.
  std::vector<LabelSpec> missing;
  for (const auto& entry : regions_of_object) {
    const auto* truth_label = truth.label(truth.region(t.truth_region[entry.first])->annotation.label);
    if (!truth_label || history.current().label_by_name(truth_label->name)) continue;
    if (std::any_of(missing.begin(), missing.end(), [&](const LabelSpec& s) { return s.name == truth_label->name; })) continue;
    missing.push_back({truth_label->name, truth_label->color, truth_label->nyu40_id, truth_label->scannet_id});
  }
  if (!missing.empty()) {
    auto created = history.edit(meta, [&](ChangeBuilder& b) -> Status {
      auto r = import_labels(b, missing);
      return r ? Status{} : Status{r.error()};
    });
    if (!created) return created.error().within("simulated label import");
    report.label_creations = 1;
    report.labels_created = missing.size();
  }
  for (const auto& [object, object_regions] : regions_of_object) {
    const RegionId region = object_regions[0];  // captured below: a structured binding cannot be (clang)
    const auto* truth_label = truth.label(truth.region(t.truth_region[object])->annotation.label);
    if (!truth_label) continue;
    const LabelId label = history.current().label_by_name(truth_label->name)->id;
    auto labelled = history.edit(meta, [&](ChangeBuilder& b) -> Status { return label_region(b, region, label); });
    if (!labelled) return labelled.error().within("simulated labelling");
    if (*labelled) ++report.labellings;
  }
  report.regions_after = history.current().region_count();
  report.oce_after = algo::oce(t.object_of_vertex, region_labels(history.current())).oce;
  return report;
}

}  // namespace sm::ops
