#include "ops/region_table.hpp"

#include <algorithm>
#include <unordered_map>

namespace sm::ops {

std::vector<RegionRow> region_rows(const model::Document& doc, bool with_members) {
  std::vector<RegionRow> rows;
  std::unordered_map<RegionId, std::size_t> row_of;
  for (const RegionId id : doc.region_ids_sorted()) {
    const auto* r = doc.region(id);
    RegionRow row;
    row.id = id;
    row.supervertices = r->supervertices.size();
    row.vertices = r->vertex_count;
    if (const auto* label = doc.label(r->annotation.label)) row.label = label->name;
    row.note = r->annotation.note;
    if (with_members) {
      row.members.assign(r->supervertices.begin(), r->supervertices.end());
      std::sort(row.members.begin(), row.members.end());
    }
    row_of.emplace(id, rows.size());
    rows.push_back(std::move(row));
  }
  if (!doc.is_segmented()) return rows;
  const auto positions = doc.mesh().positions();
  // Per supervertex first (supervertex ids are dense), then per region: no hash lookup per vertex.
  std::vector<Eigen::AlignedBox3f> sv_bounds(doc.supervertex_count());
  const auto sv = doc.segmentation()->supervertex_of_vertex();
  for (std::size_t v = 0; v < positions.size(); ++v) sv_bounds[sv[v]].extend(positions[v]);
  for (std::size_t s = 0; s < sv_bounds.size(); ++s)
    rows[row_of.at(doc.region_of(static_cast<model::SupervertexIndex>(s)))].bounds.extend(sv_bounds[s]);
  return rows;
}

}  // namespace sm::ops
