#include "ops/region_palette.hpp"

#include <algorithm>
#include <cmath>

#include "ops/vertex_colors.hpp"

namespace sm::ops {

namespace {
double distance(const model::Rgb8& a, const model::Rgb8& b) {
  const double dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return std::sqrt(dr * dr + dg * dg + db * db);
}

// The k-th candidate colour of a region: its id's own colour first (k = 0), so that a region
// with no clash keeps the colour it had before this palette.
model::Rgb8 candidate(model::RegionId region, std::uint64_t k) {
  return k == 0 ? id_color(raw(region)) : id_color(raw(region) ^ (k * 0x9e3779b97f4a7c15ull));
}
constexpr std::uint64_t kCandidates = 32;
}  // namespace

SupervertexAdjacency supervertex_adjacency(const model::Mesh& mesh, const model::Segmentation& segmentation) {
  SupervertexAdjacency out;
  const auto sv = segmentation.supervertex_of_vertex();
  for (const auto& f : mesh.faces()) {
    for (int e = 0; e < 3; ++e) {
      auto a = sv[f[e]], b = sv[f[(e + 1) % 3]];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      out.pairs.emplace_back(a, b);
    }
  }
  std::sort(out.pairs.begin(), out.pairs.end());
  out.pairs.erase(std::unique(out.pairs.begin(), out.pairs.end()), out.pairs.end());
  return out;
}

std::unordered_map<model::RegionId, model::Rgb8> region_palette(const model::Document& doc,
                                                                const SupervertexAdjacency& adjacency) {
  const std::vector<model::RegionId> ids = doc.region_ids_sorted();
  std::unordered_map<model::RegionId, std::size_t> index;
  index.reserve(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) index.emplace(ids[i], i);
  // Region adjacency, lower index → its lower-index neighbours (the ones coloured before it).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(adjacency.pairs.size());
  for (const auto& [a, b] : adjacency.pairs) {
    if (a >= doc.supervertex_count() || b >= doc.supervertex_count()) continue;  // another segmentation's
    auto ra = static_cast<std::uint32_t>(index.at(doc.region_of(a))), rb = static_cast<std::uint32_t>(index.at(doc.region_of(b)));
    if (ra == rb) continue;
    if (ra < rb) std::swap(ra, rb);
    edges.emplace_back(ra, rb);  // (later, earlier)
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  std::vector<model::Rgb8> colors(ids.size());
  std::size_t e = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::size_t first = e;
    while (e < edges.size() && edges[e].first == i) ++e;
    model::Rgb8 best{};
    double best_gap = -1;
    for (std::uint64_t k = 0; k < kCandidates; ++k) {
      const model::Rgb8 c = candidate(ids[i], k);
      double gap = 1e9;
      for (std::size_t n = first; n < e; ++n) gap = std::min(gap, distance(c, colors[edges[n].second]));
      if (gap > best_gap) best = c, best_gap = gap;
      if (gap >= kPaletteApart) break;
    }
    colors[i] = best;
  }
  std::unordered_map<model::RegionId, model::Rgb8> out;
  out.reserve(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) out.emplace(ids[i], colors[i]);
  return out;
}

}  // namespace sm::ops
