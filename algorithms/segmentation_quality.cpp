#include "algorithms/segmentation_quality.hpp"

#include <algorithm>
#include <unordered_map>

#include "algorithms/oce.hpp"

namespace sm::algo {

namespace {

// Counts of (segment, object) over the counted elements, and per-object totals.
struct Table {
  std::unordered_map<std::uint64_t, std::size_t> cell;  // segment << 32 | object
  std::unordered_map<std::int32_t, std::size_t> object_size;
  std::unordered_map<std::uint32_t, std::size_t> void_in_segment;
};

Table table_of(std::span<const std::int32_t> truth, std::span<const std::uint32_t> segment) {
  Table t;
  const std::size_t n = std::min(truth.size(), segment.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (truth[i] < 0) {
      ++t.void_in_segment[segment[i]];
      continue;
    }
    ++t.cell[std::uint64_t{segment[i]} << 32 | static_cast<std::uint32_t>(truth[i])];
    ++t.object_size[truth[i]];
  }
  return t;
}

}  // namespace

std::vector<MergedSegment> merged_object_segments(std::span<const std::int32_t> truth, std::span<const std::uint32_t> segment,
                                                  const MergedObjectsOptions& options) {
  const Table t = table_of(truth, segment);
  std::unordered_map<std::uint32_t, std::vector<std::int32_t>> held;
  for (const auto& [key, count] : t.cell) {
    const auto object = static_cast<std::int32_t>(static_cast<std::uint32_t>(key));
    const std::size_t size = t.object_size.at(object);
    if (size < options.min_object_vertices) continue;
    if (static_cast<double>(count) >= options.min_share * static_cast<double>(size))
      held[static_cast<std::uint32_t>(key >> 32)].push_back(object);
  }
  std::vector<MergedSegment> out;
  for (auto& [s, objects] : held) {
    if (objects.size() < 2) continue;
    std::sort(objects.begin(), objects.end());
    const auto v = t.void_in_segment.find(s);
    MergedSegment m{s, std::move(objects), {}, {}, v == t.void_in_segment.end() ? 0 : v->second};
    for (const auto o : m.objects) {
      m.inside.push_back(t.cell.at(std::uint64_t{s} << 32 | static_cast<std::uint32_t>(o)));
      m.size.push_back(t.object_size.at(o));
    }
    out.push_back(std::move(m));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.segment < b.segment; });
  return out;
}

double outside_majority_share(std::span<const std::int32_t> truth, std::span<const std::uint32_t> segment) {
  const Table t = table_of(truth, segment);
  struct Best {
    std::size_t count = 0;
    std::int32_t object = -1;
  };
  std::unordered_map<std::uint32_t, Best> best;
  std::size_t counted = 0;
  for (const auto& [key, count] : t.cell) {
    const auto s = static_cast<std::uint32_t>(key >> 32);
    const auto object = static_cast<std::int32_t>(static_cast<std::uint32_t>(key));
    Best& b = best[s];
    if (count > b.count || (count == b.count && object < b.object)) b = {count, object};
    counted += count;
  }
  if (counted == 0) return 0.0;
  std::size_t inside = 0;
  for (const auto& [s, b] : best) inside += b.count;
  return static_cast<double>(counted - inside) / static_cast<double>(counted);
}

SegmentationFigures segmentation_figures(std::span<const std::int32_t> truth, std::span<const std::uint32_t> supervertex,
                                         std::span<const std::uint32_t> region_of_supervertex,
                                         const MergedObjectsOptions& options) {
  std::vector<std::uint32_t> region(supervertex.size());
  for (std::size_t v = 0; v < region.size(); ++v) region[v] = region_of_supervertex[supervertex[v]];
  SegmentationFigures f;
  f.supervertex_oce = oce(truth, supervertex).oce;
  f.region_oce = oce(truth, region).oce;
  f.merged_regions = merged_object_segments(truth, region, options);
  f.crossing_share = outside_majority_share(truth, supervertex);
  return f;
}

}  // namespace sm::algo
