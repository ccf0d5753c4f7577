#include "app/mesh_lod.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace sm::app {

model::HugeVector<std::uint32_t> coarse_faces(const model::Mesh& mesh, std::size_t target_faces) {
  if (mesh.face_count() <= target_faces || target_faces == 0) return {};
  const auto positions = mesh.positions();
  const auto faces = mesh.faces();
  double area = 0;
  Eigen::AlignedBox3f box;
  for (const auto& p : positions) box.extend(p);
  for (const auto& f : faces)
    area += 0.5 * (positions[f[1]] - positions[f[0]]).cross(positions[f[2]] - positions[f[0]]).norm();
  // A surface of area A cut into cells of side s has about A / s² occupied cells, and a
  // triangulated surface has about two faces per vertex.
  const double cell = std::max(std::sqrt(area / (0.5 * static_cast<double>(target_faces))), 1e-6);
  const Eigen::Vector3f lo = box.min();
  const auto key_of = [&](const Eigen::Vector3f& p) {
    const auto q = ((p - lo).cast<double>() / cell).cast<std::int64_t>();
    return static_cast<std::uint64_t>(q.x()) | static_cast<std::uint64_t>(q.y()) << 21 |
           static_cast<std::uint64_t>(q.z()) << 42;
  };
  std::unordered_map<std::uint64_t, std::uint32_t> representative;
  representative.reserve(target_faces);
  model::HugeVector<std::uint32_t> rep(positions.size());  // huge pages: first touch is the cost here
  for (std::uint32_t v = 0; v < positions.size(); ++v)
    rep[v] = representative.try_emplace(key_of(positions[v]), v).first->second;
  model::HugeVector<std::uint32_t> out;
  out.reserve(target_faces * 3 + target_faces / 2);
  for (const auto& f : faces) {
    const std::uint32_t a = rep[f[0]], b = rep[f[1]], c = rep[f[2]];
    if (a == b || b == c || a == c) continue;  // collapsed inside a cell
    out.insert(out.end(), {a, b, c});
  }
  return out;
}

}  // namespace sm::app
