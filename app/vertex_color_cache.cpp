#include "app/vertex_color_cache.hpp"

#include <algorithm>

namespace sm::app {

namespace {

// Sorted vertex indices → runs, joining those closer than `gap`.
std::vector<VertexRange> runs_of(std::vector<std::size_t>& vertices, std::size_t gap) {
  std::sort(vertices.begin(), vertices.end());
  std::vector<VertexRange> runs;
  for (const std::size_t v : vertices) {
    if (!runs.empty() && v - (runs.back().first + runs.back().count) <= gap)
      runs.back().count = v + 1 - runs.back().first;
    else
      runs.push_back({v, 1});
  }
  return runs;
}

}  // namespace

std::vector<VertexRange> VertexColorCache::update(const model::Document& doc, ops::ColorBy by, std::size_t gap) {
  // In the modes where a vertex takes its supervertex's colour, a change of regions or labels
  // is found among the supervertices (thousands), and only their vertices are touched: a merge
  // at 1.5M vertices costs the merged regions' vertices, not a pass over the scene.
  if (doc.segmentation() && doc.segmentation() != adjacency_of_) {
    adjacency_ = ops::supervertex_adjacency(doc.mesh(), *doc.segmentation());
    adjacency_of_ = doc.segmentation();
  }
  const ops::SupervertexAdjacency* adjacency = doc.segmentation() ? &adjacency_ : nullptr;
  auto fresh_sv = ops::supervertex_colors(doc, by, adjacency);
  const bool same_hierarchy = by == by_ && !fresh_sv.empty() && fresh_sv.size() == sv_colors_.size() &&
                              colors_.size() == doc.mesh().vertex_count() && doc.segmentation() == segmentation_;
  if (same_hierarchy) {
    const auto& seg = *doc.segmentation();
    std::vector<std::size_t> changed;
    for (model::SupervertexIndex s = 0; s < fresh_sv.size(); ++s) {
      if (fresh_sv[s] == sv_colors_[s]) continue;
      for (const auto v : seg.vertices_of(s)) {
        colors_[v] = fresh_sv[s];
        changed.push_back(v);
      }
    }
    sv_colors_ = std::move(fresh_sv);
    return runs_of(changed, gap);
  }
  auto fresh = ops::vertex_colors(doc, by, adjacency);
  std::vector<VertexRange> runs;
  if (fresh.size() != colors_.size() || by != by_) {
    if (!fresh.empty()) runs.push_back({0, fresh.size()});
  } else {
    std::vector<std::size_t> changed;
    for (std::size_t v = 0; v < fresh.size(); ++v)
      if (fresh[v] != colors_[v]) changed.push_back(v);
    runs = runs_of(changed, gap);
  }
  colors_ = std::move(fresh);
  sv_colors_ = std::move(fresh_sv);
  segmentation_ = doc.segmentation();
  by_ = by;
  return runs;
}

}  // namespace sm::app
