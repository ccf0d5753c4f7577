#include "algorithms/supported_changes.hpp"

#include <algorithm>
#include <numeric>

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
  bool back = false;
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
  // Objects are labels ≥ 0 (void, −1, is never restored); areas by label.
  std::int32_t max_label = -1;
  for (std::size_t p = 0; p < n; ++p) max_label = std::max({max_label, projected[p], aligned[p]});
  std::vector<std::size_t> projected_area(static_cast<std::size_t>(max_label + 1), 0);
  for (std::size_t p = 0; p < n; ++p)
    if (edges.valid[p] && projected[p] >= 0) ++projected_area[static_cast<std::size_t>(projected[p])];

  Pieces pieces;
  pieces.parent.resize(n);
  std::vector<std::int32_t> piece_of_root(n, -1);
  std::vector<std::uint32_t> changed;
  std::vector<PieceStats> stats;
  std::vector<std::uint8_t> aligned_boundary(n, 0);
  for (int round = 0; round < o.rounds; ++round) {
    // The pieces: 4-connected changed pixels of one (projected, aligned) pair.
    changed.clear();
    for (std::size_t p = 0; p < n; ++p)
      if (aligned[p] != projected[p]) changed.push_back(static_cast<std::uint32_t>(p));
    if (changed.empty()) break;
    for (const std::uint32_t p : changed) pieces.parent[p] = p;
    const auto same = [&](std::size_t p, std::size_t q) {
      return aligned[q] != projected[q] && aligned[q] == aligned[p] && projected[q] == projected[p];
    };
    for (const std::uint32_t p : changed) {
      if (p % uw > 0 && same(p, p - 1)) pieces.unite(p, p - 1);
      if (p >= uw && same(p, p - uw)) pieces.unite(p, static_cast<std::uint32_t>(p - uw));
    }
    stats.clear();
    for (const std::uint32_t p : changed) {
      const std::uint32_t root = pieces.find(p);
      if (piece_of_root[root] < 0) {
        piece_of_root[root] = static_cast<std::int32_t>(stats.size());
        stats.emplace_back();
      }
    }
    if (round == 0) report.pieces = stats.size();
    // The aligned boundary where it can be new: at a changed pixel or next to one (elsewhere
    // both sides are as projected, and the projected boundary is no chord).
    std::fill(aligned_boundary.begin(), aligned_boundary.end(), 0);
    const auto mark = [&](std::size_t p) {
      if (!edges.valid[p] || aligned_boundary[p]) return;
      const std::size_t x = p % uw, y = p / uw;
      const auto differs = [&](std::size_t q) { return edges.valid[q] && aligned[q] != aligned[p]; };
      aligned_boundary[p] = (x > 0 && differs(p - 1)) || (x + 1 < uw && differs(p + 1)) || (y > 0 && differs(p - uw)) ||
                            (y + 1 < static_cast<std::size_t>(h) && differs(p + uw));
    };
    for (const std::uint32_t p : changed) {
      const std::size_t x = p % uw, y = p / uw;
      mark(p);
      if (x > 0) mark(p - 1);
      if (x + 1 < uw) mark(p + 1);
      if (y > 0) mark(p - uw);
      if (y + 1 < static_cast<std::size_t>(h)) mark(p + uw);
    }
    const auto chords = find_chords(w, h, aligned_boundary, edges.distance, from_distance, o.support, chord_length);
    for (const std::uint32_t p : changed) {
      PieceStats& s = stats[static_cast<std::size_t>(piece_of_root[pieces.find(p)])];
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
    // Which pieces go back, and why (the first rule each failed).
    for (PieceStats& s : stats) {
      const double support = s.new_boundary ? static_cast<double>(s.new_supported) / static_cast<double>(s.new_boundary) : 1.0;
      const double old_support = s.old_boundary ? static_cast<double>(s.old_supported) / static_cast<double>(s.old_boundary) : 0.0;
      s.back = true;
      if (s.reach > reach) ++report.too_far;
      else if (support < o.min_support || support <= old_support) ++report.unsupported;
      else if (s.chord) ++report.chords;
      else s.back = false;
    }
    // Objects that would keep less than min_kept of their projected area get it all back.
    std::vector<std::size_t> lost(projected_area.size(), 0);
    for (const std::uint32_t p : changed)
      if (projected[p] >= 0 && !stats[static_cast<std::size_t>(piece_of_root[pieces.find(p)])].back) ++lost[static_cast<std::size_t>(projected[p])];
    std::vector<char> restore(projected_area.size(), 0);
    for (std::size_t l = 0; l < lost.size(); ++l)
      if (lost[l] && static_cast<double>(projected_area[l] - lost[l]) < o.min_kept * static_cast<double>(projected_area[l])) {
        restore[l] = 1;
        ++report.objects_restored;
      }
    bool any = false;
    for (const std::uint32_t p : changed) {
      const bool back = stats[static_cast<std::size_t>(piece_of_root[pieces.find(p)])].back ||
                        (projected[p] >= 0 && restore[static_cast<std::size_t>(projected[p])]);
      if (back) aligned[p] = projected[p];
      any |= back;
    }
    for (const std::uint32_t p : changed) piece_of_root[p] = -1;
    report.kept = 0;
    for (const PieceStats& s : stats) report.kept += s.back ? 0 : 1;
    if (!any) break;
  }
  return report;
}

}  // namespace sm::algo
