#include "app/stroke_picker.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace sm::app {

std::optional<std::uint32_t> IdBuffer::face_at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return std::nullopt;
  const std::uint32_t id = ids[static_cast<std::size_t>(y) * width + x];
  if (id == 0) return std::nullopt;
  return id - 1;
}

std::optional<model::VertexIndex> vertex_at(const IdBuffer& buffer, const model::Mesh& mesh, int x, int y) {
  const auto face = buffer.face_at(x, y);
  if (!face || *face >= mesh.face_count()) return std::nullopt;
  const auto& f = mesh.faces()[*face];
  std::optional<model::VertexIndex> best;
  float best_d = 0;
  for (const auto v : f) {
    const Eigen::Vector4f clip = buffer.view_projection * mesh.positions()[v].homogeneous();
    if (clip.w() <= 0) continue;
    const float sx = (clip.x() / clip.w() * 0.5f + 0.5f) * static_cast<float>(buffer.width) - 0.5f;
    const float sy = (0.5f - clip.y() / clip.w() * 0.5f) * static_cast<float>(buffer.height) - 0.5f;
    const float d = (sx - static_cast<float>(x)) * (sx - static_cast<float>(x)) +
                    (sy - static_cast<float>(y)) * (sy - static_cast<float>(y));
    if (!best || d < best_d) best = v, best_d = d;
  }
  return best ? best : std::optional<model::VertexIndex>(f[0]);
}

std::vector<model::VertexIndex> stroke_vertices(const IdBuffer& buffer, const model::Mesh& mesh,
                                                const std::vector<Eigen::Vector2i>& points) {
  std::vector<model::VertexIndex> out;
  std::unordered_set<model::VertexIndex> seen;
  auto visit = [&](int x, int y) {
    if (auto v = vertex_at(buffer, mesh, x, y); v && seen.insert(*v).second) out.push_back(*v);
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i == 0) {
      visit(points[0].x(), points[0].y());
      continue;
    }
    const Eigen::Vector2i a = points[i - 1], b = points[i];
    const int steps = std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y()));
    for (int s = 1; s <= steps; ++s) {
      const float t = static_cast<float>(s) / static_cast<float>(steps);
      visit(static_cast<int>(std::lround(a.x() + t * (b.x() - a.x()))), static_cast<int>(std::lround(a.y() + t * (b.y() - a.y()))));
    }
  }
  return out;
}

}  // namespace sm::app
