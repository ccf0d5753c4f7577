#include "format/scannet_kept.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "model/ids.hpp"

namespace sm::format {

std::uint64_t vertex_hash(std::uint32_t vertex) {
  // splitmix64's finaliser: neighbouring indices spread over all 64 bits, so sums of different
  // sets collide only by chance (2^-64).
  std::uint64_t z = std::uint64_t{vertex} + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string encode_kept_objects(std::span<const KeptObject> objects) {
  std::string text;
  for (const auto& o : objects) {
    if (!text.empty()) text += ' ';
    text += model::id_to_hex(o.vertices) + ":" + std::to_string(o.group_id) + ":" + std::to_string(o.object_id);
  }
  return text;
}

std::vector<KeptObject> decode_kept_objects(const std::string& text) {
  std::vector<KeptObject> out;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    const auto first = item.find(':'), second = item.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) return {};  // not ours: keep nothing
    const auto hash = model::id_from_hex(std::string_view(item).substr(0, first));
    KeptObject o;
    const char* end = item.data() + item.size();
    const auto a = std::from_chars(item.data() + first + 1, item.data() + second, o.group_id);
    const auto b = std::from_chars(item.data() + second + 1, end, o.object_id);
    if (!hash || a.ec != std::errc() || b.ec != std::errc() || b.ptr != end) return {};
    o.vertices = *hash;
    out.push_back(o);
  }
  return out;
}

std::map<model::RegionId, ExportObject> export_objects(const model::Document& doc) {
  std::map<model::RegionId, ExportObject> out;
  if (!doc.is_segmented()) return out;
  const auto& seg = *doc.segmentation();
  std::vector<std::uint64_t> sv_hash(seg.supervertex_count(), 0);
  std::vector<model::VertexIndex> sv_first(seg.supervertex_count());
  for (std::size_t s = 0; s < sv_hash.size(); ++s) {
    const auto vertices = seg.vertices_of(static_cast<model::SupervertexIndex>(s));
    sv_first[s] = vertices.front();
    for (const auto v : vertices) sv_hash[s] += vertex_hash(v);
  }
  std::map<std::uint64_t, KeptObject> kept;
  if (const auto it = doc.metadata().find(kScannetObjectsKey); it != doc.metadata().end())
    for (const auto& o : decode_kept_objects(it->second)) kept.emplace(o.vertices, o);

  std::vector<std::pair<model::VertexIndex, model::RegionId>> fresh;  // by smallest vertex
  std::int64_t next_group = 0, next_object = 0;
  std::set<std::int64_t> used_groups, used_objects;
  for (const auto& [id, entry] : doc.regions()) {
    if (entry.annotation.label == model::LabelId::none || entry.supervertices.empty()) continue;
    std::uint64_t hash = 0;
    auto first = std::numeric_limits<model::VertexIndex>::max();
    for (const auto s : entry.supervertices) {
      hash += sv_hash[s];
      first = std::min(first, sv_first[s]);
    }
    const auto match = kept.find(hash);
    if (match != kept.end() && !used_groups.contains(match->second.group_id) &&
        !used_objects.contains(match->second.object_id)) {
      const KeptObject& k = match->second;
      out[id] = {k.group_id, k.object_id};
      used_groups.insert(k.group_id);
      used_objects.insert(k.object_id);
      next_group = std::max(next_group, k.group_id + 1);
      next_object = std::max(next_object, k.object_id + 1);
      kept.erase(match);
    } else {
      fresh.emplace_back(first, id);
    }
  }
  std::sort(fresh.begin(), fresh.end());
  for (const auto& [first, id] : fresh) out[id] = {next_group++, next_object++};
  return out;
}

std::map<model::RegionId, std::int64_t> export_object_ids(const model::Document& doc) {
  std::map<model::RegionId, std::int64_t> out;
  for (const auto& [id, o] : export_objects(doc)) out[id] = o.object_id;
  return out;
}

std::string encode_palette(std::span<const std::uint32_t> labels, std::span<const model::Rgb8> colors) {
  std::map<std::uint32_t, std::optional<model::Rgb8>> palette;  // nothing: drawn in several colours
  for (std::size_t v = 0; v < labels.size() && v < colors.size(); ++v) {
    auto [it, fresh] = palette.emplace(labels[v], colors[v]);
    if (!fresh && it->second && *it->second != colors[v]) it->second.reset();
  }
  std::string text;
  char buf[32];
  for (const auto& [value, color] : palette) {
    if (!color) continue;
    std::snprintf(buf, sizeof buf, "%s%u:%02x%02x%02x", text.empty() ? "" : " ", value, (*color)[0], (*color)[1], (*color)[2]);
    text += buf;
  }
  return text;
}

std::map<std::uint32_t, model::Rgb8> decode_palette(const std::string& text) {
  std::map<std::uint32_t, model::Rgb8> out;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    std::uint32_t value = 0, rgb = 0;
    const auto colon = item.find(':');
    if (colon == std::string::npos || item.size() != colon + 7) return {};
    const auto a = std::from_chars(item.data(), item.data() + colon, value);
    const auto b = std::from_chars(item.data() + colon + 1, item.data() + item.size(), rgb, 16);
    if (a.ec != std::errc() || a.ptr != item.data() + colon || b.ec != std::errc() || b.ptr != item.data() + item.size())
      return {};
    out[value] = {static_cast<std::uint8_t>(rgb >> 16), static_cast<std::uint8_t>(rgb >> 8), static_cast<std::uint8_t>(rgb)};
  }
  return out;
}

}  // namespace sm::format
