#pragma once
// Pictures of a document that people would rather look at than read: the mesh coloured by one
// level of the hierarchy, from above, from a raised corner, or from one of its frames.

#include <string>

#include <span>

#include "algorithms/image.hpp"
#include "algorithms/legend.hpp"
#include "algorithms/rasterize.hpp"
#include "model/document.hpp"
#include "ops/vertex_colors.hpp"

namespace sm::ops {

struct RenderView {
  enum class Kind { top, iso, frame } kind = Kind::iso;
  std::size_t frame = 0;  // position of the frame, for Kind::frame

  // "top", "iso" or "frame:N".
  static Result<RenderView> parse(std::string_view text);
};

struct RenderRequest {
  ColorBy color_by = ColorBy::rgb;
  RenderView view;
  int width = 1280, height = 960;  // for frame views: the frame's own size unless set (> 0)
  bool legend = true;              // a label legend when colouring by label
};

// The camera of a view, and whether it culls back faces (overviews look into a room through the
// backs of its near walls; a frame's camera is inside and sees fronts). For frame views a size
// ≤ 0 keeps the frame's own. Shared by render and by stroke picking, so a pick sees exactly what
// a render shows.
struct ViewCamera {
  algo::Camera camera;
  bool cull_back_faces = true;
};
Result<ViewCamera> view_camera(const model::Document& doc, const RenderView& view, int width, int height);

Result<algo::RgbImage> render(const model::Document& doc, const RenderRequest& request);

// The mesh in colours of the caller's choosing (one per vertex: search hits, masks, picks), flat
// shaded so ids stay crisp, with an optional legend.
Result<algo::RgbImage> render_vertex_colors(const model::Document& doc, std::span<const model::Rgb8> colors,
                                            const RenderView& view, int width, int height,
                                            std::span<const algo::LegendEntry> legend = {});

}  // namespace sm::ops
