#pragma once
// From screen pixels to mesh vertices through the id buffer (face index + 1 per pixel): the
// app's side of REF-1/REF-2. The stroke's polyline is walked pixel by pixel, so a fast drag
// that skips pixels between mouse events still touches every region it crosses.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "model/ids.hpp"
#include "model/mesh.hpp"

namespace sm::app {

struct IdBuffer {
  int width = 0, height = 0;
  std::vector<std::uint32_t> ids;  // face + 1, rows top to bottom; 0 = background
  Eigen::Matrix4f view_projection = Eigen::Matrix4f::Identity();  // the camera it was drawn with

  bool empty() const { return ids.empty(); }
  std::optional<std::uint32_t> face_at(int x, int y) const;
};

// The vertex under pixel (x, y): of the face there, the corner that projects nearest to it.
std::optional<model::VertexIndex> vertex_at(const IdBuffer& buffer, const model::Mesh& mesh, int x, int y);

// The vertices under a polyline of pixels, in stroke order, each once. Pixels on background
// are skipped; an empty result means the stroke touched no surface.
std::vector<model::VertexIndex> stroke_vertices(const IdBuffer& buffer, const model::Mesh& mesh,
                                                const std::vector<Eigen::Vector2i>& points);

}  // namespace sm::app
