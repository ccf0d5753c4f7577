#include "algorithms/supported_changes.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "algorithms/label_boundaries.hpp"

namespace sm::algo {

namespace {

// Union–find over pixel indices, with path halving.
struct Pieces {
  std::vector<std::uint32_t> parent;
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

struct PieceStats {
  float reach = 0;
  std::size_t new_boundary = 0, new_supported = 0, old_boundary = 0, old_supported = 0;
  bool chord = false;
  std::int32_t from = -1;  // the projected object the piece took pixels from
};

}  // namespace

SupportedChangeReport keep_supported_changes(std::span<const std::int32_t> projected, std::span<std::int32_t> aligned,
                                             const EdgeMap& edges, const SupportedChangeOptions& o) {
  SupportedChangeReport report;
  const int w = edges.width, h = edges.height;
  const auto uw = static_cast<std::size_t>(w);
  const std::size_t n = uw * static_cast<std::size_t>(h);
  if (n == 0 || projected.size() != n || aligned.size() != n) return report;
  const double side = std::max(w, h);
  const double reach = o.reach_fraction * side, chord_length = o.chord_fraction * side;
  for (std::size_t p = 0; p < n; ++p)
    if (!edges.valid[p]) aligned[p] = projected[p];
  const auto projected_boundary = label_boundary(w, h, projected, edges.valid);
  const auto from_distance = distance_to(w, h, projected_boundary);
  std::unordered_map<std::int32_t, std::size_t> projected_area;
  for (std::size_t p = 0; p < n; ++p)
    if (edges.valid[p]) ++projected_area[projected[p]];

  Pieces pieces;
  pieces.parent.resize(n);
  bool first_round = true;
  for (int round = 0; round < o.rounds; ++round) {
    // The pieces: 4-connected changed pixels of one (projected, aligned) pair.
    std::iota(pieces.parent.begin(), pieces.parent.end(), 0u);
    const auto changed = [&](std::size_t p) { return aligned[p] != projected[p]; };
    for (std::size_t p = 0; p < n; ++p) {
      if (!changed(p)) continue;
      const std::size_t x = p % uw;
      const auto same = [&](std::size_t q) {
        return changed(q) && aligned[q] == aligned[p] && projected[q] == projected[p];
      };
      if (x > 0 && same(p - 1)) pieces.unite(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(p - 1));
      if (p >= uw && same(p - uw)) pieces.unite(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(p - uw));
    }
    const auto aligned_boundary = label_boundary(w, h, aligned, edges.valid);
    const auto chords = find_chords(w, h, aligned_boundary, edges.distance, from_distance, o.support, chord_length);
    std::unordered_map<std::uint32_t, PieceStats> stats;
    for (std::size_t p = 0; p < n; ++p) {
      if (!changed(p)) continue;
      PieceStats& s = stats[pieces.find(static_cast<std::uint32_t>(p))];
      s.from = projected[p];
      s.reach = std::max(s.reach, from_distance[p]);
      const bool on_edge = edges.distance[p] <= o.support;
      const std::size_t x = p % uw, y = p / uw;
      bool new_side = false, old_side = false;
      const auto look = [&](std::size_t q) {
        if (!edges.valid[q]) return;
        new_side |= aligned[q] != aligned[p];
        old_side |= projected[q] != projected[p];
        s.chord |= chords.of_pixel[q] >= 0;
      };
      if (x > 0) look(p - 1);
      if (x + 1 < uw) look(p + 1);
      if (y > 0) look(p - uw);
      if (y + 1 < static_cast<std::size_t>(h)) look(p + uw);
      s.chord |= chords.of_pixel[p] >= 0;
      if (new_side) ++s.new_boundary, s.new_supported += on_edge;
      if (old_side) ++s.old_boundary, s.old_supported += on_edge;
    }
    if (first_round) report.pieces = stats.size();
    // Which pieces go back, and why (the first rule each failed).
    std::unordered_map<std::uint32_t, bool> revert;
    std::unordered_map<std::int32_t, std::size_t> lost;  // projected object → pixels it lost in kept pieces
    for (const auto& [root, s] : stats) {
      const double support = s.new_boundary ? static_cast<double>(s.new_supported) / static_cast<double>(s.new_boundary) : 1.0;
      const double old_support = s.old_boundary ? static_cast<double>(s.old_supported) / static_cast<double>(s.old_boundary) : 0.0;
      bool back = true;
      if (s.reach > reach) ++report.too_far;
      else if (support < o.min_support || support <= old_support) ++report.unsupported;
      else if (s.chord) ++report.chords;
      else back = false;
      if (back) revert[root] = true;
    }
    for (std::size_t p = 0; p < n; ++p)
      if (changed(p) && !revert.count(pieces.find(static_cast<std::uint32_t>(p)))) ++lost[projected[p]];
    // Objects that would keep less than min_kept of their projected area get it all back.
    std::unordered_map<std::int32_t, bool> restore;
    for (const auto& [label, count] : lost)
      if (label >= 0 && static_cast<double>(projected_area[label] - count) < o.min_kept * static_cast<double>(projected_area[label])) {
        restore[label] = true;
        ++report.objects_restored;
      }
    bool any = false;
    for (std::size_t p = 0; p < n; ++p)
      if (changed(p) && (revert.count(pieces.find(static_cast<std::uint32_t>(p))) || restore.count(projected[p]))) {
        aligned[p] = projected[p];
        any = true;
      }
    first_round = false;
    if (!any) break;
  }
  // What is left changed is kept.
  std::unordered_map<std::uint32_t, bool> kept;
  for (std::size_t p = 0; p < n; ++p)
    if (aligned[p] != projected[p]) kept[pieces.find(static_cast<std::uint32_t>(p))] = true;
  report.kept = kept.size();

  return report;
}

}  // namespace sm::algo
