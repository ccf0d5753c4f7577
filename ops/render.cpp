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

namespace {

algo::RgbImage shaded(const model::Document& doc, const ViewCamera& view, std::span<const model::Rgb8> colors,
                      bool interpolate, double lighting, const algo::RasterOptions& options) {
  const model::Mesh& mesh = doc.mesh();
  const auto raster = algo::rasterize(mesh.position_matrix(), mesh.face_matrix(), options);
  algo::ShadeOptions shading;
  shading.interpolate = interpolate;
  shading.lighting = lighting;
  return algo::shade(raster, mesh.position_matrix(), mesh.face_matrix(), colors, view.camera, shading);
}

Result<algo::RasterOptions> raster_options(const ViewCamera& view) {
  algo::RasterOptions options;
  options.camera = view.camera;
  options.far = 1e4;
  options.cull_back_faces = view.cull_back_faces;
  if (auto problem = options.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  return options;
}

}  // namespace

Result<algo::RgbImage> render(const model::Document& doc, const RenderRequest& request) {
  auto view = view_camera(doc, request.view, request.width, request.height);
  if (!view) return view.error();
  auto options = raster_options(*view);
  if (!options) return options.error();
  const auto colors = vertex_colors(doc, request.color_by);
  const bool rgb = request.color_by == ColorBy::rgb;
  auto image = shaded(doc, *view, colors, /*interpolate=*/rgb, rgb ? 0.15 : 0.4, *options);  // ids stay crisp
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

Result<algo::RgbImage> render_vertex_colors(const model::Document& doc, std::span<const model::Rgb8> colors,
                                            const RenderView& view_kind, int width, int height,
                                            std::span<const algo::LegendEntry> legend) {
  if (colors.size() != doc.mesh().vertex_count())
    return Error(ErrorCode::invalid_argument, "one colour per vertex is needed");
  auto view = view_camera(doc, view_kind, width, height);
  if (!view) return view.error();
  auto options = raster_options(*view);
  if (!options) return options.error();
  auto image = shaded(doc, *view, colors, false, 0.4, *options);
  if (!legend.empty()) algo::draw_legend(image, std::vector<algo::LegendEntry>(legend.begin(), legend.end()));
  return image;
}

}  // namespace sm::ops
