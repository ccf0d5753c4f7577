#pragma once
// The object-search case of the generator, shared by the search tests and search_bench: a room
// as scanned (noise, holes, broken thin parts), segmented automatically, with its ground truth;
// the model its repeated chairs or tables are copies of; the regions that make up each copy.

#include <map>
#include <string>
#include <vector>

#include "ops/generate.hpp"
#include "ops/segment.hpp"
#include "tests/support/scenes.hpp"

namespace sm::testing {

struct ScannedRoom {
  ops::History doc{model::Document(grid_mesh(2, 2))};
  ops::History truth{model::Document(grid_mesh(2, 2))};
};

inline Result<ScannedRoom> scanned_room(std::uint64_t seed, std::size_t vertices) {
  ops::GenerateRequest request;
  request.scene.seed = seed;
  request.scene.target_vertices = vertices;
  request.scene.position_noise = 0.002;
  request.scene.hole_fraction = 0.03;
  request.scene.broken_thin_parts = 0.15;
  request.frames.count = 0;
  auto scene = ops::generate(request);
  if (!scene) return scene.error();
  ScannedRoom room;
  room.doc = ops::scene_document(*scene, request);
  room.truth = ops::ground_truth_document(*scene, request);
  auto done = room.doc.edit(meta("Segment"), [](ops::ChangeBuilder& b) -> Status {
    // The paper's segmentation, which search's thresholds were measured on (spec/search.md); the
    // default `scan` mode's finer regions (SEG-39) give F 0.642 on SRC-40 and fail SRC-21.
    auto r = ops::segment(b, ops::SegmentRequest::of(ops::SegmentMode::paper));
    return r ? Status{} : Status{r.error()};
  });
  if (!done) return done.error();
  return room;
}

// The most repeated chair or table model of the truth (notes name models); empty when none.
inline std::string most_repeated_model(const model::Document& truth) {
  std::map<std::string, int> count;
  for (const auto& [id, r] : truth.regions()) ++count[r.annotation.note];
  std::string best;
  for (const auto& [note, n] : count)
    if ((note.rfind("chair/", 0) == 0 || note.rfind("table/", 0) == 0) && (best.empty() || n > count[best])) best = note;
  return best;
}

// For each truth instance of `note`, the document's regions with more than half their vertices
// inside it (what eval search takes as the template).
inline std::vector<std::vector<model::RegionId>> instance_templates(const model::Document& doc,
                                                                    const model::Document& truth,
                                                                    const std::string& note) {
  std::vector<std::vector<model::RegionId>> out;
  for (const auto id : truth.region_ids_sorted()) {
    if (truth.region(id)->annotation.note != note) continue;
    std::map<model::RegionId, std::uint64_t> inside;
    for (const auto v : truth.vertices_of(id)) ++inside[doc.region_of_vertex(v)];
    std::vector<model::RegionId> regions;
    for (const auto& [r, count] : inside)
      if (2 * count > doc.region(r)->vertex_count) regions.push_back(r);
    out.push_back(regions);
  }
  return out;
}

}  // namespace sm::testing
