#pragma once
// What an interchange round trip must preserve of a document, with the ids it cannot: the
// mesh, the partitions vertex → supervertex and vertex → region (each relabelled by first
// occurrence), each region's label by name and classes, and the label set.

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "model/document.hpp"

namespace sm::testing {

struct DocumentShape {
  std::uint64_t mesh_hash = 0;
  std::vector<std::uint32_t> supervertex_of_vertex, region_of_vertex;
  std::vector<std::string> label_of_region;  // by canonical region, "" = unlabelled
  std::map<std::string, std::tuple<std::optional<int>, std::optional<int>>> labels;  // name → nyu40, scannet
  std::vector<std::pair<model::Intrinsics, Eigen::Matrix4d>> cameras;  // per frame, in capture order
  std::map<std::size_t, std::vector<std::int64_t>> masks;  // frame position → canonical region per pixel, -1 void
  bool operator==(const DocumentShape& o) const {
    return mesh_hash == o.mesh_hash && supervertex_of_vertex == o.supervertex_of_vertex && region_of_vertex == o.region_of_vertex &&
           label_of_region == o.label_of_region && labels == o.labels && cameras == o.cameras && masks == o.masks;
  }
};

inline DocumentShape shape_of(const model::Document& doc) {
  DocumentShape s;
  s.mesh_hash = doc.mesh().content_hash();
  std::map<model::RegionId, std::uint32_t> region_canon;
  if (doc.is_segmented()) {
    std::map<std::uint32_t, std::uint32_t> sv_canon;
    for (model::VertexIndex v = 0; v < doc.mesh().vertex_count(); ++v) {
      const auto sv = doc.segmentation()->supervertex_of(v);
      s.supervertex_of_vertex.push_back(sv_canon.emplace(sv, static_cast<std::uint32_t>(sv_canon.size())).first->second);
      const auto r = doc.region_of_vertex(v);
      const auto [it, fresh] = region_canon.emplace(r, static_cast<std::uint32_t>(region_canon.size()));
      if (fresh) {
        const auto* label = doc.label(doc.region(r)->annotation.label);
        s.label_of_region.push_back(label ? label->name : "");
      }
      s.region_of_vertex.push_back(it->second);
    }
  }
  for (const auto& [id, label] : doc.labels()) s.labels[label.name] = {label.nyu40_id, label.scannet_id};
  for (const auto& f : doc.frames()) s.cameras.emplace_back(f.intrinsics, f.camera_to_world);
  for (const auto& [frame, mask] : doc.masks()) {
    auto& pixels = s.masks[*doc.frame_position(frame)];
    for (const auto r : mask.to_pixels()) {
      const auto it = region_canon.find(r);
      pixels.push_back(it == region_canon.end() ? -1 : std::int64_t{it->second});
    }
  }
  return s;
}

}  // namespace sm::testing
