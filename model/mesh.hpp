#pragma once
// The scene mesh: immutable after construction, so vertex and face indices are stable identities
// for everything that refers to them (hierarchy, correspondences, merges between annotators).

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <span>

#include "model/error.hpp"
#include "model/huge_allocator.hpp"

namespace sm::model {

using Vec3f = Eigen::Vector3f;
using Face = std::array<std::uint32_t, 3>;
using Rgb8 = std::array<std::uint8_t, 3>;

// What a mesh is made from. Colours and normals are either empty or one per vertex.
struct MeshData {
  HugeVector<Vec3f> positions;  // #V
  HugeVector<Face> faces;       // #F, counter-clockwise seen from outside
  HugeVector<Rgb8> colors;      // #V or empty
  HugeVector<Vec3f> normals;    // #V or empty
};

class Mesh {
 public:
  // Checks every face index against #V and every coordinate for finiteness (INV-1, INV-2).
  static Result<std::shared_ptr<const Mesh>> create(MeshData data);

  std::size_t vertex_count() const { return data_.positions.size(); }
  std::size_t face_count() const { return data_.faces.size(); }
  std::span<const Vec3f> positions() const { return data_.positions; }
  std::span<const Face> faces() const { return data_.faces; }
  std::span<const Rgb8> colors() const { return data_.colors; }
  std::span<const Vec3f> normals() const { return data_.normals; }
  bool has_colors() const { return !data_.colors.empty(); }
  bool has_normals() const { return !data_.normals.empty(); }

  // Positions as a #V by 3 row-major matrix view, for the algorithms.
  Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> position_matrix() const;
  // Faces as a #F by 3 row-major matrix view.
  Eigen::Map<const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>> face_matrix() const;

  // xxHash of the canonical bytes, computed once at construction.
  std::uint64_t content_hash() const { return hash_; }
  std::size_t memory_bytes() const;

  explicit Mesh(MeshData data, std::uint64_t hash) : data_(std::move(data)), hash_(hash) {}

 private:
  MeshData data_;
  std::uint64_t hash_ = 0;
};

}  // namespace sm::model
