#include "model/mesh.hpp"


#include <cmath>
#include <string>

#include "model/content_hasher.hpp"

namespace sm::model {

namespace {

Status check_finite(const HugeVector<Vec3f>& points, const char* what) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      return Error(ErrorCode::invalid_argument, std::string(what) + " of vertex " + std::to_string(i) + " is not finite");
  return {};
}

}  // namespace

Result<std::shared_ptr<const Mesh>> Mesh::create(MeshData data) {
  const std::size_t nv = data.positions.size();
  if (nv > 0xFFFFFFFFull) return Error(ErrorCode::unsupported, "more than 2^32 vertices");
  SM_TRY(check_finite(data.positions, "position"));
  if (!data.colors.empty() && data.colors.size() != nv)
    return Error(ErrorCode::invalid_argument, "mesh has " + std::to_string(data.colors.size()) +
                                                  " colours for " + std::to_string(nv) + " vertices");
  if (!data.normals.empty()) {
    if (data.normals.size() != nv)
      return Error(ErrorCode::invalid_argument, "mesh has " + std::to_string(data.normals.size()) +
                                                    " normals for " + std::to_string(nv) + " vertices");
    SM_TRY(check_finite(data.normals, "normal"));
  }
  for (std::size_t f = 0; f < data.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (data.faces[f][k] >= nv)
        return Error(ErrorCode::out_of_range, "face " + std::to_string(f) + " names vertex " +
                                                  std::to_string(data.faces[f][k]) + " of " + std::to_string(nv));

  ContentHasher h;
  h.array(data.positions);
  h.array(data.faces);
  h.array(data.colors);
  h.array(data.normals);
  const std::uint64_t hash = h.digest();
  return std::shared_ptr<const Mesh>(std::make_shared<Mesh>(std::move(data), hash));
}

Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> Mesh::position_matrix() const {
  return {data_.positions.empty() ? nullptr : data_.positions[0].data(), Eigen::Index(vertex_count()), 3};
}

Eigen::Map<const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>> Mesh::face_matrix() const {
  return {data_.faces.empty() ? nullptr : data_.faces[0].data(), Eigen::Index(face_count()), 3};
}

std::size_t Mesh::memory_bytes() const {
  return data_.positions.size() * sizeof(Vec3f) + data_.faces.size() * sizeof(Face) +
         data_.colors.size() * sizeof(Rgb8) + data_.normals.size() * sizeof(Vec3f);
}

}  // namespace sm::model
