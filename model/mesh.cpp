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

// INV-1, INV-2 and the array sizes: what create() and a deferred mesh's load check.
Status check_data(const MeshData& data) {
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
  return {};
}

MeshSummary summary_of(const MeshData& data, std::uint64_t hash) {
  return {data.positions.size(), data.faces.size(), !data.colors.empty(), !data.normals.empty(), hash};
}

std::uint64_t hash_of(const MeshData& data) {
  ContentHasher h;
  h.array(data.positions);
  h.array(data.faces);
  h.array(data.colors);
  h.array(data.normals);
  return h.digest();
}

}  // namespace

Mesh::Mesh(MeshData data, std::uint64_t hash) : summary_(summary_of(data, hash)), data_(std::move(data)), loaded_(true) {}

Mesh::Mesh(const MeshSummary& summary, std::shared_ptr<const MeshSource> source)
    : summary_(summary), loaded_(false), source_(std::move(source)) {}

Result<std::shared_ptr<const Mesh>> Mesh::create(MeshData data) {
  SM_TRY(check_data(data));
  const std::uint64_t hash = hash_of(data);
  return std::shared_ptr<const Mesh>(std::make_shared<Mesh>(std::move(data), hash));
}

std::shared_ptr<const Mesh> Mesh::deferred(const MeshSummary& summary, std::shared_ptr<const MeshSource> source) {
  SM_ASSERT(source != nullptr, "a deferred mesh needs a source");
  return std::make_shared<const Mesh>(summary, std::move(source));
}

Status Mesh::load() const {
  if (is_loaded()) return {};
  std::lock_guard lock(load_mutex_);
  if (is_loaded()) return {};
  auto data = source_->load();
  if (!data) return data.error();
  SM_TRY(check_data(*data));
  // The recorded summary is what the document's content hash was computed with: arrays that
  // differ from it are a damaged file, never silently another mesh.
  if (summary_of(*data, hash_of(*data)) != summary_)
    return Error(ErrorCode::corrupt_data, "the mesh does not match the summary recorded with the document");
  data_ = std::move(*data);
  source_.reset();
  loaded_.store(true, std::memory_order_release);
  return {};
}

void Mesh::load_or_throw() const {
  auto loaded = load();
  if (!loaded) throw MeshLoadError(loaded.error());
}

Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> Mesh::position_matrix() const {
  return {data_.positions.empty() ? nullptr : data_.positions[0].data(), Eigen::Index(vertex_count()), 3};
}

Eigen::Map<const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>> Mesh::face_matrix() const {
  return {data_.faces.empty() ? nullptr : data_.faces[0].data(), Eigen::Index(face_count()), 3};
}

std::size_t Mesh::memory_bytes() const {
  return vertex_count() * (sizeof(Vec3f) + (has_colors() ? sizeof(Rgb8) : 0) + (has_normals() ? sizeof(Vec3f) : 0)) +
         face_count() * sizeof(Face);
}

}  // namespace sm::model
