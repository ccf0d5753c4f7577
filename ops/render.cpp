#include "ops/render.hpp"

#include <charconv>
#include <set>

#include "algorithms/legend.hpp"
#include "algorithms/rasterize.hpp"
#include "algorithms/shade.hpp"
#include "algorithms/view_camera.hpp"

namespace sm::ops {

Result<RenderView> RenderView::parse(std::string_view text) {
  if (text == "top") return RenderView{Kind::top, 0};
  if (text == "iso") return RenderView{Kind::iso, 0};
  if (text.rfind("frame:", 0) == 0) {
    std::size_t n = 0;
    const auto digits = text.substr(6);
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (ec == std::errc{} && end == digits.data() + digits.size() && !digits.empty()) return RenderView{Kind::frame, n};
  }
  return Error(ErrorCode::invalid_argument, "view \"" + std::string(text) + "\" is not top, iso or frame:N");
}

Result<ViewCamera> view_camera(const model::Document& doc, const RenderView& view, int width, int height) {
  const model::Mesh& mesh = doc.mesh();
  if (mesh.face_count() == 0) return Error(ErrorCode::invalid_argument, "the mesh has no faces to render");
  ViewCamera out;
  if (view.kind == RenderView::Kind::frame) {
    if (view.frame >= doc.frames().size())
      return Error(ErrorCode::out_of_range, "frame " + std::to_string(view.frame) + " does not exist (the document has " +
                                                std::to_string(doc.frames().size()) + " frames)");
    const model::Frame& f = doc.frames()[view.frame];
    const double sx = width > 0 ? static_cast<double>(width) / f.intrinsics.width : 1.0;
    const double sy = height > 0 ? static_cast<double>(height) / f.intrinsics.height : 1.0;
    out.camera = {f.intrinsics.fx * sx, f.intrinsics.fy * sy, (f.intrinsics.cx + 0.5) * sx - 0.5,
                  (f.intrinsics.cy + 0.5) * sy - 0.5, static_cast<int>(f.intrinsics.width * sx),
                  static_cast<int>(f.intrinsics.height * sy), f.camera_to_world.inverse()};
    out.cull_back_faces = false;
    return out;
  }
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    return Error(ErrorCode::invalid_argument, "image size must be 1 … 16384 pixels a side");
  const auto p = mesh.position_matrix();
  const Eigen::Vector3d lo = p.colwise().minCoeff().cast<double>().transpose();
  const Eigen::Vector3d hi = p.colwise().maxCoeff().cast<double>().transpose();
  out.camera = algo::framing_camera(lo, hi, view.kind == RenderView::Kind::top ? algo::ViewKind::top : algo::ViewKind::iso,
                                    width, height);
  return out;
}

Result<algo::RgbImage> render(const model::Document& doc, const RenderRequest& request) {
  const model::Mesh& mesh = doc.mesh();
  auto view = view_camera(doc, request.view, request.width, request.height);
  if (!view) return view.error();
  const algo::Camera camera = view->camera;
  algo::RasterOptions options;
  options.camera = camera;
  options.far = 1e4;
  options.cull_back_faces = view->cull_back_faces;
  if (auto problem = options.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  const auto raster = algo::rasterize(mesh.position_matrix(), mesh.face_matrix(), options);
  const auto colors = vertex_colors(doc, request.color_by);
  algo::ShadeOptions shading;
  shading.interpolate = request.color_by == ColorBy::rgb;  // ids stay crisp
  shading.lighting = request.color_by == ColorBy::rgb ? 0.15 : 0.4;
  auto image = algo::shade(raster, mesh.position_matrix(), mesh.face_matrix(), colors, camera, shading);
  if (request.legend && request.color_by == ColorBy::label) {
    std::set<model::LabelId> used;
    for (const auto& [id, r] : doc.regions())
      if (r.annotation.label != model::LabelId::none && !r.supervertices.empty()) used.insert(r.annotation.label);
    std::vector<algo::LegendEntry> entries;
    for (model::LabelId id : used) entries.push_back({doc.label(id)->name, doc.label(id)->color});
    if (!entries.empty()) algo::draw_legend(image, entries);
  }
  return image;
}

}  // namespace sm::ops
