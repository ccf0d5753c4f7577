#pragma once
// The lower level of the hierarchy: vertex → supervertex, with the inverse index
// supervertex → vertices (CSR), so "vertices of a supervertex" costs its size.
// Immutable and shared: a segmentation is replaced whole, never edited.

#include <cstdint>
#include <memory>
#include <span>

#include "model/error.hpp"
#include "model/huge_allocator.hpp"
#include "model/ids.hpp"

namespace sm::model {

class Segmentation {
 public:
  // `supervertex_of_vertex` has one entry per vertex; supervertex indices must be dense:
  // every index in 0 … S−1 owns at least one vertex (INV-4).
  static Result<std::shared_ptr<const Segmentation>> create(HugeVector<SupervertexIndex> supervertex_of_vertex);

  std::size_t vertex_count() const { return supervertex_of_vertex_.size(); }
  std::size_t supervertex_count() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::span<const SupervertexIndex> supervertex_of_vertex() const { return supervertex_of_vertex_; }
  SupervertexIndex supervertex_of(VertexIndex v) const { return supervertex_of_vertex_[v]; }
  std::span<const VertexIndex> vertices_of(SupervertexIndex s) const {
    return {vertices_.data() + offsets_[s], vertices_.data() + offsets_[s + 1]};
  }
  std::uint32_t size_of(SupervertexIndex s) const { return offsets_[s + 1] - offsets_[s]; }

  std::uint64_t content_hash() const { return hash_; }
  std::size_t memory_bytes() const;

  Segmentation(HugeVector<SupervertexIndex> sv, HugeVector<std::uint32_t> offsets, HugeVector<VertexIndex> vertices,
               std::uint64_t hash)
      : supervertex_of_vertex_(std::move(sv)), offsets_(std::move(offsets)), vertices_(std::move(vertices)), hash_(hash) {}

 private:
  HugeVector<SupervertexIndex> supervertex_of_vertex_;
  HugeVector<std::uint32_t> offsets_;   // S + 1
  HugeVector<VertexIndex> vertices_;    // V, grouped by supervertex, ascending within each
  std::uint64_t hash_ = 0;
};

}  // namespace sm::model
