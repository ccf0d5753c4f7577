#include "ops/evaluate.hpp"

#include <Eigen/Geometry>

#include <unordered_map>

namespace sm::ops {

namespace {

// Dense int labels of each vertex at a level: supervertex indices, or regions numbered by id order.
std::vector<std::int32_t> vertex_labels(const model::Document& doc, Level level) {
  const auto& seg = *doc.segmentation();
  std::vector<std::int32_t> out(doc.mesh().vertex_count());
  if (level == Level::supervertex) {
    for (std::size_t v = 0; v < out.size(); ++v) out[v] = static_cast<std::int32_t>(seg.supervertex_of(static_cast<model::VertexIndex>(v)));
    return out;
  }
  std::unordered_map<model::RegionId, std::int32_t> number;
  for (model::RegionId id : doc.region_ids_sorted()) number.emplace(id, static_cast<std::int32_t>(number.size()));
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = number.at(doc.region_of_vertex(static_cast<model::VertexIndex>(v)));
  return out;
}

std::vector<double> vertex_areas(const model::Mesh& mesh) {
  std::vector<double> area(mesh.vertex_count(), 0.0);
  const auto p = mesh.positions();
  for (const auto& f : mesh.faces()) {
    const double a = 0.5 * (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]).norm();
    for (int k = 0; k < 3; ++k) area[f[static_cast<std::size_t>(k)]] += a / 3.0;
  }
  return area;
}

}  // namespace

std::vector<std::int32_t> truth_objects(const model::Document& truth, Unlabelled unlabelled) {
  std::vector<std::int32_t> out(truth.mesh().vertex_count(), -1);
  if (!truth.is_segmented()) return out;
  const auto& seg = *truth.segmentation();
  std::int32_t object = 0;
  for (const model::RegionId id : truth.region_ids_sorted()) {
    const model::RegionEntry& region = *truth.region(id);
    const bool counted = unlabelled == Unlabelled::object || region.annotation.label != model::LabelId::none;
    if (counted)
      for (const auto s : region.supervertices)
        for (const auto v : seg.vertices_of(s)) out[v] = object;
    ++object;
  }
  return out;
}

Result<algo::OceResult> evaluate_oce(const model::Document& doc, const model::Document& truth, const OceRequest& request) {
  if (doc.mesh().content_hash() != truth.mesh().content_hash())
    return Error(ErrorCode::invalid_argument, "the document and the ground truth are not over the same mesh");
  if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document is not segmented (run segment first)");
  if (!truth.is_segmented()) return Error(ErrorCode::precondition, "the ground truth is not segmented");
  const auto g = algo::without_label_boundaries(truth_objects(truth, request.unlabelled), truth.mesh().faces(),
                                                request.boundary_tolerance);
  const auto s = vertex_labels(doc, request.level);
  const auto weights = request.area_weighted ? vertex_areas(doc.mesh()) : std::vector<double>{};
  auto result = algo::oce(g, s, weights);
  if (!result.error.empty()) return Error(ErrorCode::invalid_argument, result.error);
  return result;
}

}  // namespace sm::ops
