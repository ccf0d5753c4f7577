#include "app/coverage.hpp"

namespace sm::app {

Coverage coverage(const model::Document& doc) {
  Coverage c;
  c.vertices = doc.mesh().vertex_count();
  for (const auto& [id, r] : doc.regions()) {
    ++c.regions;
    if (r.annotation.label == model::LabelId::none) continue;
    ++c.labelled_regions;
    c.labelled_vertices += r.vertex_count;
  }
  return c;
}

std::optional<model::RegionId> largest_unlabelled_region(const model::Document& doc) {
  std::optional<model::RegionId> best;
  std::uint64_t most = 0;
  for (const auto& [id, r] : doc.regions()) {
    if (r.annotation.label != model::LabelId::none || r.vertex_count == 0) continue;
    // Ties go to the smaller id, so the answer does not depend on hash-map order.
    if (r.vertex_count > most || (r.vertex_count == most && best && raw(id) < raw(*best))) {
      most = r.vertex_count;
      best = id;
    }
  }
  return best;
}

}  // namespace sm::app
