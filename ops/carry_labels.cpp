#include "ops/carry_labels.hpp"

#include <algorithm>
#include <map>

namespace sm::ops {

CarriedLabels carry_labels(const model::Document& before, std::span<const model::SupervertexIndex> supervertex_of_vertex,
                           std::span<const std::uint32_t> region_of_supervertex,
                           std::vector<model::RegionAnnotation>& annotations) {
  CarriedLabels carried;
  if (!before.is_segmented()) return carried;
  for (const auto& [id, entry] : before.regions())
    if (entry.annotation.label != model::LabelId::none) ++carried.labelled_before;
  if (carried.labelled_before == 0) return carried;

  // Per new region: vertices per old region (ordered, so ties resolve the same on every run).
  std::vector<std::map<model::RegionId, std::uint64_t>> overlap(annotations.size());
  const auto& old_of_sv = before.region_of_supervertex();
  const auto& old_segmentation = *before.segmentation();
  for (std::size_t v = 0; v < supervertex_of_vertex.size(); ++v) {
    const model::RegionId old = old_of_sv[old_segmentation.supervertex_of(static_cast<model::VertexIndex>(v))];
    ++overlap[region_of_supervertex[supervertex_of_vertex[v]]][old];
  }
  const auto label_of = [&](model::RegionId r) { return before.region(r)->annotation.label; };
  for (std::size_t n = 0; n < overlap.size(); ++n) {
    std::map<model::LabelId, std::uint64_t> by_label;
    for (const auto& [old, count] : overlap[n]) by_label[label_of(old)] += count;
    auto winner = by_label.begin();
    for (auto it = by_label.begin(); it != by_label.end(); ++it)
      if (it->second > winner->second) winner = it;
    if (winner == by_label.end() || winner->first == model::LabelId::none) continue;
    model::RegionId source = model::RegionId::none;
    std::uint64_t most = 0;
    for (const auto& [old, count] : overlap[n])
      if (label_of(old) == winner->first && count > most) source = old, most = count;
    annotations[n] = model::RegionAnnotation{winner->first, before.region(source)->annotation.note};
    ++carried.labelled_after;
    carried.kept_vertices += winner->second;
  }
  for (const auto& [id, entry] : before.regions())
    if (entry.annotation.label != model::LabelId::none) carried.labelled_vertices += entry.vertex_count;
  return carried;
}

}  // namespace sm::ops
