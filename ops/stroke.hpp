#pragma once
// Strokes and picks (paper §6): what an annotator's gesture touches. A stroke is a list of
// vertex ids, of 3D points (each picks its nearest vertex), or of screen points seen through a
// view's camera (each picks the vertex under it, as the app's id buffer does). Commands then
// read the supervertices or regions under the stroke. spec/refine.md REF-1 … REF-4.

#include <Eigen/Core>

#include <variant>
#include <vector>

#include "model/document.hpp"
#include "ops/render.hpp"

namespace sm::ops {

using model::RegionId;

struct VertexStroke {
  std::vector<model::VertexIndex> vertices;
};
struct PointStroke {
  std::vector<Eigen::Vector3f> points;  // world coordinates, metres
  // REF-5: a point farther than this from its nearest vertex is an error, not a pick of
  // whatever lies nearest (a point in mid-air above the floor would pick the floor).
  float tolerance = kPointTolerance;
  static constexpr float kPointTolerance = 0.1f;  // metres; why this value: spec/refine.md REF-5
};
struct ScreenStroke {
  RenderView view;
  int width = 1280, height = 960;       // the view's image size (frame views: ≤ 0 keeps the frame's)
  std::vector<Eigen::Vector2f> points;  // pixel coordinates, (0, 0) the centre of the top-left pixel
};
using Stroke = std::variant<VertexStroke, PointStroke, ScreenStroke>;

// The vertex under each stroke point, in stroke order (REF-1, REF-2). Errors: an empty stroke, a
// vertex id out of range, a non-finite point or one farther than its tolerance from the mesh,
// a screen point outside the image or on no surface.
Result<std::vector<model::VertexIndex>> stroke_vertices(const model::Document& doc, const Stroke& stroke);

// The distinct supervertices / regions under the stroke, in the order the stroke first reaches
// them (REF-3). The document must be segmented.
Result<std::vector<model::SupervertexIndex>> stroke_supervertices(const model::Document& doc, const Stroke& stroke);
Result<std::vector<RegionId>> stroke_regions(const model::Document& doc, const Stroke& stroke);

}  // namespace sm::ops
