#include "ops/region_table.hpp"

#include <algorithm>
#include <cctype>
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

Result<RegionId> find_region_id(std::span<const RegionId> sorted_ids, const std::string& text) {
  const bool hex = !text.empty() && text.size() <= 16 && text.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos;
  if (!hex) return Error(ErrorCode::invalid_argument, "\"" + text + "\" is not a region id (hex digits, as `regions` lists them)");
  if (text.size() == 16) return RegionId{*model::id_from_hex(text)};
  if (text.size() < kMinimumIdPrefix)
    return Error(ErrorCode::invalid_argument, "region id prefix \"" + text + "\" is too short (give at least " +
                                                  std::to_string(kMinimumIdPrefix) + " hex digits)");
  std::string prefix = text;
  for (char& c : prefix) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // Ids sort as numbers, and so as their fixed-width hex: the matches are one run.
  const auto low = static_cast<std::uint64_t>(*model::id_from_hex(prefix)) << (4 * (16 - prefix.size()));
  auto first = std::lower_bound(sorted_ids.begin(), sorted_ids.end(), RegionId{low});
  std::vector<RegionId> matches;
  for (auto it = first; it != sorted_ids.end() && model::id_to_hex(model::raw(*it)).starts_with(prefix); ++it)
    matches.push_back(*it);
  if (matches.empty()) return Error(ErrorCode::not_found, "no region id starts with \"" + text + "\"");
  if (matches.size() > 1) {
    std::string listed;
    for (std::size_t i = 0; i < matches.size() && i < 10; ++i) listed += (i ? ", " : "") + model::id_to_hex(model::raw(matches[i]));
    if (matches.size() > 10) listed += ", …";
    return Error(ErrorCode::invalid_argument, "region id prefix \"" + text + "\" is ambiguous: " + std::to_string(matches.size()) +
                                                  " regions start with it (" + listed + ")");
  }
  return matches.front();
}

}  // namespace sm::ops
