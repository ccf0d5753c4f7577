#include "ops/stroke.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "algorithms/nearest_vertex.hpp"
#include "algorithms/rasterize.hpp"

namespace sm::ops {

namespace {

std::string point_text(const Eigen::Vector2f& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%g, %g)", static_cast<double>(p.x()), static_cast<double>(p.y()));
  return buf;
}

// "point 2 (1.2, 0.8, 0.4) is 0.38 m from the mesh (its nearest vertex); the tolerance is 0.05 m"
std::string far_point_text(const PointStroke& s, std::size_t k, double distance) {
  char buf[256];
  const auto& p = s.points[k];
  std::snprintf(buf, sizeof buf, "point %zu (%g, %g, %g) is %.3f m from the mesh (its nearest vertex); the tolerance is %g m",
                k + 1, static_cast<double>(p.x()), static_cast<double>(p.y()), static_cast<double>(p.z()), distance,
                static_cast<double>(s.tolerance));
  return buf;
}

// REF-2: only the pixels the stroke covers are rasterized — the view's camera cropped to the
// stroke's bounding box (same projection, a smaller image), so a pick costs a pass over the
// faces, not a full render.
Result<std::vector<model::VertexIndex>> screen_vertices(const model::Document& doc, const ScreenStroke& stroke) {
  auto view = view_camera(doc, stroke.view, stroke.width, stroke.height);
  if (!view) return view.error();
  const algo::Camera& camera = view->camera;
  std::vector<Eigen::Vector2i> pixels;
  for (const auto& p : stroke.points) {
    const double x = std::round(p.x()), y = std::round(p.y());
    if (!std::isfinite(x) || !std::isfinite(y) || x < 0 || y < 0 || x >= camera.width || y >= camera.height)
      return Error(ErrorCode::out_of_range, "screen point " + point_text(p) + " lies outside the " +
                                                std::to_string(camera.width) + "×" + std::to_string(camera.height) + " view");
    pixels.emplace_back(static_cast<int>(x), static_cast<int>(y));
  }
  Eigen::Vector2i lo = pixels[0], hi = pixels[0];
  for (const auto& q : pixels) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  algo::RasterOptions options;
  options.camera = camera;
  options.camera.cx -= lo.x();
  options.camera.cy -= lo.y();
  options.camera.width = hi.x() - lo.x() + 1;
  options.camera.height = hi.y() - lo.y() + 1;
  options.far = 1e4;
  options.cull_back_faces = view->cull_back_faces;
  if (auto problem = options.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  const model::Mesh& mesh = doc.mesh();
  const auto raster = algo::rasterize(mesh.position_matrix(), mesh.face_matrix(), options);
  const auto vertex = algo::vertex_at_pixels(raster, mesh.position_matrix(), mesh.face_matrix(), options.camera);
  std::vector<model::VertexIndex> out;
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const auto local = pixels[k] - lo;
    const std::int32_t v = vertex[static_cast<std::size_t>(local.y()) * options.camera.width + local.x()];
    if (v < 0) return Error(ErrorCode::not_found, "screen point " + point_text(stroke.points[k]) + " hits no surface");
    out.push_back(static_cast<model::VertexIndex>(v));
  }
  return out;
}

}  // namespace

Result<std::vector<model::VertexIndex>> stroke_vertices(const model::Document& doc, const Stroke& stroke) {
  const std::size_t n = doc.mesh().vertex_count();
  return std::visit(
      [&](const auto& s) -> Result<std::vector<model::VertexIndex>> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, VertexStroke>) {
          if (s.vertices.empty()) return Error(ErrorCode::invalid_argument, "the stroke is empty");
          for (const auto v : s.vertices)
            if (v >= n)
              return Error(ErrorCode::out_of_range,
                           "vertex " + std::to_string(v) + " is out of range (the mesh has " + std::to_string(n) + ")");
          return s.vertices;
        } else if constexpr (std::is_same_v<T, PointStroke>) {
          if (s.points.empty()) return Error(ErrorCode::invalid_argument, "the stroke is empty");
          if (n == 0) return Error(ErrorCode::invalid_argument, "the mesh has no vertices to pick");
          for (const auto& p : s.points)
            if (!p.allFinite()) return Error(ErrorCode::invalid_argument, "a stroke point is not finite");
          const auto nearest = algo::nearest_vertices(doc.mesh().position_matrix(), s.points);
          for (std::size_t k = 0; k < s.points.size(); ++k) {
            const double distance = (doc.mesh().positions()[nearest[k]] - s.points[k]).norm();
            if (distance > s.tolerance) return Error(ErrorCode::out_of_range, far_point_text(s, k, distance));
          }
          return std::vector<model::VertexIndex>(nearest.begin(), nearest.end());
        } else {
          if (s.points.empty()) return Error(ErrorCode::invalid_argument, "the stroke is empty");
          return screen_vertices(doc, s);
        }
      },
      stroke);
}

Result<std::vector<model::SupervertexIndex>> stroke_supervertices(const model::Document& doc, const Stroke& stroke) {
  if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document is not segmented (run segment first)");
  auto vertices = stroke_vertices(doc, stroke);
  if (!vertices) return vertices.error();
  std::vector<model::SupervertexIndex> out;
  std::unordered_set<model::SupervertexIndex> seen;
  for (const auto v : *vertices) {
    const auto s = doc.segmentation()->supervertex_of(v);
    if (seen.insert(s).second) out.push_back(s);
  }
  return out;
}

Result<std::vector<RegionId>> stroke_regions(const model::Document& doc, const Stroke& stroke) {
  auto supervertices = stroke_supervertices(doc, stroke);
  if (!supervertices) return supervertices.error();
  std::vector<RegionId> out;
  for (const auto s : *supervertices)
    if (std::find(out.begin(), out.end(), doc.region_of(s)) == out.end()) out.push_back(doc.region_of(s));
  return out;
}

}  // namespace sm::ops
