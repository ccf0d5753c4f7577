#pragma once
// The scene mesh: immutable after construction, so vertex and face indices are stable identities
// for everything that refers to them (hierarchy, correspondences, merges between annotators).

#include <Eigen/Core>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>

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

// What a mesh is known by without its arrays: counts, which optional arrays it has, and the
// content hash of its canonical bytes. A document file records it beside the current state, so
// that an edit which needs no geometry never decodes the mesh (spec/format.md FMT-81).
struct MeshSummary {
  std::uint64_t vertices = 0, faces = 0;
  bool colors = false, normals = false;
  std::uint64_t content_hash = 0;
  bool operator==(const MeshSummary&) const = default;
};

// Decodes the arrays of a deferred mesh (format/ gives one reading a file's mesh section).
class MeshSource {
 public:
  virtual ~MeshSource() = default;
  virtual Result<MeshData> load() const = 0;
};

// Thrown when a deferred mesh's arrays are first used and cannot be decoded or do not match its
// summary: only code that opened a document saying it needs no geometry, and then used it, on a
// damaged file, meets it. `load()` is the way to find out as an error value.
class MeshLoadError : public std::runtime_error {
 public:
  explicit MeshLoadError(Error e) : std::runtime_error(e.what()), error(std::move(e)) {}
  Error error;
};

class Mesh {
 public:
  // Checks every face index against #V and every coordinate for finiteness (INV-1, INV-2).
  static Result<std::shared_ptr<const Mesh>> create(MeshData data);
  // A mesh known by `summary` whose arrays `source` decodes when they are first asked for (or at
  // load()); they are then checked as create() checks them and against the summary.
  static std::shared_ptr<const Mesh> deferred(const MeshSummary& summary, std::shared_ptr<const MeshSource> source);

  // Decodes a deferred mesh's arrays now; ok at once for a mesh that has them. Thread-safe.
  Status load() const;
  bool is_loaded() const { return loaded_.load(std::memory_order_acquire); }

  std::size_t vertex_count() const { return static_cast<std::size_t>(summary_.vertices); }
  std::size_t face_count() const { return static_cast<std::size_t>(summary_.faces); }
  // The arrays (decoding a deferred mesh first: MeshLoadError when it cannot be).
  std::span<const Vec3f> positions() const { return data().positions; }
  std::span<const Face> faces() const { return data().faces; }
  std::span<const Rgb8> colors() const { return data().colors; }
  std::span<const Vec3f> normals() const { return data().normals; }
  bool has_colors() const { return summary_.colors; }
  bool has_normals() const { return summary_.normals; }
  const MeshSummary& summary() const { return summary_; }

  // Positions as a #V by 3 row-major matrix view, for the algorithms.
  Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> position_matrix() const;
  // Faces as a #F by 3 row-major matrix view.
  Eigen::Map<const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>> face_matrix() const;

  // xxHash of the canonical bytes, computed once at construction (a deferred mesh: recorded).
  std::uint64_t content_hash() const { return summary_.content_hash; }
  // The arrays' bytes (as they are or will be once decoded).
  std::size_t memory_bytes() const;

  Mesh(MeshData data, std::uint64_t hash);
  Mesh(const MeshSummary& summary, std::shared_ptr<const MeshSource> source);

 private:
  const MeshData& data() const {
    if (!is_loaded()) load_or_throw();
    return data_;
  }
  void load_or_throw() const;

  MeshSummary summary_;
  mutable MeshData data_;  // written once, under load_mutex_, before loaded_ is set
  mutable std::atomic<bool> loaded_{false};
  mutable std::mutex load_mutex_;
  mutable std::shared_ptr<const MeshSource> source_;  // dropped once loaded
};

}  // namespace sm::model
