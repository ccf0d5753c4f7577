#include "algorithms/alignment_measure.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/label_boundaries.hpp"

namespace sm::algo {

std::string AlignmentMeasureOptions::validate() const {
  if (!(interior_radius > 0 && min_object_pixels >= 0 && kept_fraction >= 0 && kept_fraction <= 1 && chord_length > 0 &&
        support >= 0 && distance_cap > 0))
    return "alignment measure: radii and lengths must be > 0, the kept fraction 0 … 1";
  return {};
}

AlignmentFigures measure_alignment(std::span<const std::int32_t> projected, std::span<const float> depth,
                                   std::span<const std::int32_t> aligned, const EdgeMap& edges,
                                   const AlignmentMeasureOptions& o) {
  AlignmentFigures f;
  const int w = edges.width, h = edges.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (n == 0 || projected.size() != n || aligned.size() != n || depth.size() != n) return f;
  const double scale = std::max(w, h) / 1296.0;
  const double interior = o.interior_radius * scale, cap = o.distance_cap * scale;
  const double min_pixels = o.min_object_pixels * scale * scale;

  const auto before = label_boundary(w, h, projected, edges.valid);
  const auto after = label_boundary(w, h, aligned, edges.valid);
  const auto occluding = occlusion_boundary(w, h, projected, depth, edges.valid);
  // Distance to the projected boundary, and which of its pixels is nearest.
  const auto nearest = nearest_pixel(w, h, before);
  const float* from_distance = nearest.distance.data();

  // Whether `label` is one of the two objects the projected boundary pixel q separates (its own
  // or a 4-neighbour's).
  const auto on_either_side = [&](std::size_t q, std::int32_t label) {
    const auto x = static_cast<int>(q % static_cast<std::size_t>(w)), y = static_cast<int>(q / static_cast<std::size_t>(w));
    const auto uw = static_cast<std::size_t>(w);
    return projected[q] == label || (x > 0 && projected[q - 1] == label) || (x + 1 < w && projected[q + 1] == label) ||
           (y > 0 && projected[q - uw] == label) || (y + 1 < h && projected[q + uw] == label);
  };
  const auto capped = [&](std::size_t p) { return std::min<double>(edges.distance[p], cap); };
  double occ_before = 0, occ_after = 0, all_before = 0, all_after = 0;
  std::int32_t max_label = -1;
  for (std::size_t p = 0; p < n; ++p) max_label = std::max(max_label, projected[p]);
  std::vector<std::pair<std::size_t, std::size_t>> area(static_cast<std::size_t>(max_label + 2));  // label + 1 → (projected, kept)
  std::size_t interior_kept = 0;
  for (std::size_t p = 0; p < n; ++p) {
    if (!edges.valid[p]) continue;
    auto& a = area[static_cast<std::size_t>(projected[p] + 1)];
    ++a.first;
    if (aligned[p] == projected[p]) ++a.second;
    if (from_distance[p] > interior) {
      ++f.interior_pixels;
      interior_kept += aligned[p] == projected[p];
    }
    if (before[p]) {
      ++f.boundary_pixels_before, all_before += capped(p);
      if (occluding[p]) ++f.occlusion_pixels_before, occ_before += capped(p);
    }
    if (after[p]) {
      ++f.boundary_pixels_after, all_after += capped(p);
      if (from_distance[p] <= interior) {
        const std::size_t q = nearest.pixel[p];
        if (occluding[q] && on_either_side(q, aligned[p])) ++f.occlusion_pixels_after, occ_after += capped(p);
      }
    }
  }
  f.interior_kept = f.interior_pixels ? static_cast<double>(interior_kept) / static_cast<double>(f.interior_pixels) : 1.0;
  const auto mean = [](double s, std::size_t c) { return c ? s / static_cast<double>(c) : 0.0; };
  f.occlusion_before = mean(occ_before, f.occlusion_pixels_before);
  f.occlusion_after = mean(occ_after, f.occlusion_pixels_after);
  f.boundary_before = mean(all_before, f.boundary_pixels_before);
  f.boundary_after = mean(all_after, f.boundary_pixels_after);
  for (std::size_t label = 1; label < area.size(); ++label) {
    const auto& a = area[label];
    if (a.first == 0 || static_cast<double>(a.first) < min_pixels) continue;
    ++f.objects;
    const double kept = static_cast<double>(a.second) / static_cast<double>(a.first);
    f.least_kept = std::min(f.least_kept, kept);
    if (kept < o.kept_fraction) ++f.objects_lost;
  }
  f.chords = find_chords(w, h, after, edges.distance, nearest.distance, o.support, o.chord_length * scale).count;
  return f;
}

}  // namespace sm::algo
