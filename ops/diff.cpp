#include "ops/diff.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>

#include "ops/merge_history.hpp"

namespace sm::ops {

namespace {

using model::Document;

std::string label_name(const Document& d, LabelId id) {
  const auto* l = d.label(id);
  return l ? l->name : "";
}

// MRG-3: greedy matching of regions by vertex overlap, smallest symmetric difference first.
std::map<RegionId, RegionId> match_by_overlap(const Document& a, const Document& b) {
  std::map<std::pair<RegionId, RegionId>, std::uint64_t> overlap;
  const std::size_t n = a.mesh().vertex_count();
  for (std::size_t v = 0; v < n; ++v) {
    const auto vi = static_cast<model::VertexIndex>(v);
    ++overlap[{a.region_of_vertex(vi), b.region_of_vertex(vi)}];
  }
  struct Pair {
    std::uint64_t cost;
    RegionId ra, rb;
  };
  std::vector<Pair> pairs;
  for (const auto& [key, common] : overlap) {
    const auto [ra, rb] = key;
    pairs.push_back({a.region(ra)->vertex_count + b.region(rb)->vertex_count - 2 * common, ra, rb});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    return std::tie(x.cost, x.ra, x.rb) < std::tie(y.cost, y.ra, y.rb);
  });
  std::map<RegionId, RegionId> match;
  std::set<RegionId> taken;
  for (const auto& p : pairs)
    if (!match.contains(p.ra) && !taken.contains(p.rb)) {
      match.emplace(p.ra, p.rb);
      taken.insert(p.rb);
    }
  return match;
}

void diff_regions(const Document& a, const Document& b, bool by_id, DocumentDiff& d) {
  if (!a.is_segmented() || !b.is_segmented()) {
    if (a.is_segmented() != b.is_segmented()) d.same_segmentation = false;
    for (const auto id : a.region_ids_sorted()) d.removed.push_back(id);
    for (const auto id : b.region_ids_sorted()) d.added.push_back(id);
    return;
  }
  d.same_segmentation = a.segmentation()->content_hash() == b.segmentation()->content_hash();
  std::map<RegionId, RegionId> match;  // A → B
  if (by_id) {
    for (const auto id : a.region_ids_sorted())
      if (b.has_region(id)) match.emplace(id, id);
  } else {
    match = match_by_overlap(a, b);
    for (const auto& [ra, rb] : match) d.matched.emplace_back(ra, rb);
  }
  std::set<RegionId> matched_b;
  for (const auto& [ra, rb] : match) matched_b.insert(rb);
  for (const auto id : a.region_ids_sorted())
    if (!match.contains(id)) d.removed.push_back(id);
  for (const auto id : b.region_ids_sorted())
    if (!matched_b.contains(id)) d.added.push_back(id);
  for (const auto& [ra, rb] : match) {
    const auto &x = a.region(ra)->annotation, &y = b.region(rb)->annotation;
    const std::string lx = label_name(a, x.label), ly = label_name(b, y.label);
    if (lx != ly || x.note != y.note) d.relabelled.push_back({ra, rb, lx, ly, x.note, y.note});
  }
  // Moves: an element whose B region is not the match of its A region moved from A's to B's.
  std::map<std::pair<RegionId, RegionId>, RegionMove> moves;
  auto moved = [&](RegionId ra, RegionId rb) {
    const auto it = match.find(ra);
    return it == match.end() || it->second != rb;
  };
  if (d.same_segmentation) {
    for (std::size_t s = 0; s < a.supervertex_count(); ++s) {
      const auto sv = static_cast<SupervertexIndex>(s);
      const RegionId ra = a.region_of(sv), rb = b.region_of(sv);
      if (!moved(ra, rb)) continue;
      auto& m = moves[{ra, rb}];
      m.from = ra, m.to = rb;
      m.supervertices.push_back(static_cast<std::uint32_t>(s));
      m.vertices += a.segmentation()->size_of(sv);
    }
  } else {
    for (std::size_t v = 0; v < a.mesh().vertex_count(); ++v) {
      const auto vi = static_cast<model::VertexIndex>(v);
      const RegionId ra = a.region_of_vertex(vi), rb = b.region_of_vertex(vi);
      if (!moved(ra, rb)) continue;
      auto& m = moves[{ra, rb}];
      m.from = ra, m.to = rb;
      ++m.vertices;
    }
  }
  for (auto& [key, m] : moves) d.moved.push_back(std::move(m));
}

void diff_labels(const Document& a, const Document& b, bool by_id, DocumentDiff& d) {
  // By id with shared history, by name otherwise (independent annotators' ids never match).
  std::map<std::string, const model::Label*> la, lb;
  auto key = [&](const model::Label& l) { return by_id ? model::id_to_hex(raw(l.id)) : l.name; };
  for (const auto& [id, l] : a.labels()) la.emplace(key(l), &l);
  for (const auto& [id, l] : b.labels()) lb.emplace(key(l), &l);
  for (const auto& [k, x] : la) {
    const auto it = lb.find(k);
    if (it == lb.end()) {
      d.labels.push_back({x->name, "", "removed"});
      continue;
    }
    const auto* y = it->second;
    if (x->name != y->name) d.labels.push_back({x->name, y->name, "renamed"});
    if (x->color != y->color) d.labels.push_back({x->name, y->name, "recoloured"});
    if (x->nyu40_id != y->nyu40_id || x->scannet_id != y->scannet_id) d.labels.push_back({x->name, y->name, "classes"});
  }
  for (const auto& [k, y] : lb)
    if (!la.contains(k)) d.labels.push_back({"", y->name, "added"});
}

void diff_frames_masks_metadata(const Document& a, const Document& b, DocumentDiff& d) {
  for (const auto& f : a.frames())
    if (!b.frame(f.id) || !(*b.frame(f.id) == f)) d.frames_removed.push_back(model::id_to_hex(raw(f.id)));
  for (const auto& f : b.frames())
    if (!a.frame(f.id) || !(*a.frame(f.id) == f)) d.frames_added.push_back(model::id_to_hex(raw(f.id)));
  std::set<FrameId> frames;
  for (const auto& [id, m] : a.masks()) frames.insert(id);
  for (const auto& [id, m] : b.masks()) frames.insert(id);
  for (const FrameId id : frames) {
    const auto *x = a.mask(id), *y = b.mask(id);
    std::size_t tiles = 0;
    if (x && y && x->width() == y->width() && x->height() == y->height()) {
      for (std::size_t t = 0; t < x->tile_count(); ++t) tiles += x->tile(t)->content_hash() != y->tile(t)->content_hash();
    } else {
      tiles = std::max(x ? x->tile_count() : 0, y ? y->tile_count() : 0);
    }
    if (tiles) d.mask_tiles_changed.emplace_back(model::id_to_hex(raw(id)), tiles);
  }
  std::set<std::string> keys;
  for (const auto& [k, v] : a.metadata()) keys.insert(k);
  for (const auto& [k, v] : b.metadata()) keys.insert(k);
  for (const auto& k : keys) {
    const auto x = a.metadata().find(k), y = b.metadata().find(k);
    const bool in_a = x != a.metadata().end(), in_b = y != b.metadata().end();
    if (in_a != in_b || (in_a && x->second != y->second)) d.metadata_changed.push_back(k);
  }
}

}  // namespace

bool DocumentDiff::empty() const {
  return only_a.empty() && only_b.empty() && same_segmentation && added.empty() && removed.empty() && relabelled.empty() &&
         moved.empty() && labels.empty() && frames_added.empty() && frames_removed.empty() && mask_tiles_changed.empty() &&
         metadata_changed.empty();
}

Result<DocumentDiff> diff(const History& a, const History& b) {
  const Document &x = a.current(), &y = b.current();
  if (x.mesh().content_hash() != y.mesh().content_hash())
    return Error(ErrorCode::invalid_argument, "the documents are not over the same mesh: there is nothing to compare");
  DocumentDiff d;
  if (const auto shared = shared_changes(a, b); shared && *shared > 0) {
    d.shared_history = true;
    d.shared_changes = *shared;
    for (std::size_t i = *shared; i < a.changes().size(); ++i) d.only_a.push_back(summarize(a.changes()[i], i));
    for (std::size_t i = *shared; i < b.changes().size(); ++i) d.only_b.push_back(summarize(b.changes()[i], i));
  }
  diff_regions(x, y, d.shared_history, d);
  diff_labels(x, y, d.shared_history, d);
  diff_frames_masks_metadata(x, y, d);
  return d;
}

}  // namespace sm::ops
