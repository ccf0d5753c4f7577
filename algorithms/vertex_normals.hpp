#pragma once
// Vertex normals of a triangle mesh (paper §4.1; spec/segmentation.md SEG-1 … SEG-5).
//
// Two flavours:
//  - `paper`: area-weighted mean of the incident face normals, normalised, then a bilateral
//    filter over the vertex graph (1-ring): spatial σ = `smoothing` × the mesh's mean edge length
//    (the paper's "smoothing 0.5", the analogue of the image algorithm's pixel-unit blur σ), range
//    σ = `normal_sigma` on |nᵢ − nⱼ|. Unit length everywhere.
//  - `scannet`: ScanNet's Segmentator exactly: an unweighted running mean of the incident unit
//    face normals, n ← lerp(n, n_f, 1/(count + 1)) in face order, not renormalised. Faces of zero
//    area (whose normal would be NaN in the Segmentator) are skipped, which changes nothing on a
//    mesh without them.
//
// Never NaN: zero-area faces (also those made by duplicate vertices) contribute nothing; a vertex
// without any face of non-zero area (or whose face normals cancel) takes the normalised mean of
// its graph neighbours' normals, and (0, 0, 1) when no neighbour has one either (SEG-3).

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>
#include <span>
#include <string>
#include <vector>

#include "algorithms/page_memory.hpp"
#include "algorithms/rasterize.hpp"  // PositionsView, FacesView

namespace sm::algo {

using NormalsMatrix = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;  // #V by 3

enum class NormalsFlavour { paper, scannet };

struct VertexNormalsOptions {
  NormalsFlavour flavour = NormalsFlavour::paper;
  // paper flavour only. Bilateral filter: spatial σ in units of the mean edge length (0 = no
  // filter), range σ on |nᵢ − nⱼ| (unit normals, so |nᵢ − nⱼ|² = 2(1 − nᵢ·nⱼ)), passes.
  double smoothing = 0.5;
  double normal_sigma = 0.5;
  int iterations = 1;
  int threads = 0;  // 0: as many as the machine has; the result never depends on it

  std::string validate() const;  // empty when valid
};

struct VertexNormalsResult {
  NormalsMatrix normals;             // #V by 3
  std::size_t degenerate_faces = 0;  // faces of zero area, skipped
  std::size_t fallback_vertices = 0; // vertices that took the fallback normal (SEG-3)
  double mean_edge_length = 0.0;     // over the undirected edges (paper flavour)
};

// The undirected edges of the vertex graph, each once, as half-edge ids e = 3f + c: corner c of
// face f names the edge (f₀, f₁), (f₀, f₂), (f₂, f₁) for c = 0, 1, 2 — the Segmentator's edge
// order. Of the half-edges of one undirected edge the smallest id is kept; edges with both ends
// equal are dropped. Ascending. Needs 3·#F < 2³².
PageVector<std::uint32_t> vertex_graph_edges(const FacesView& faces, std::size_t vertex_count, int threads = 0);

// The two endpoints of half-edge e (see vertex_graph_edges), in the Segmentator's direction.
inline std::array<std::uint32_t, 2> half_edge_ends(const FacesView& faces, std::uint32_t e) {
  const std::uint32_t f = e / 3, c = e - 3 * f;
  const std::uint32_t a = faces(f, c == 2 ? 2 : 0);
  const std::uint32_t b = faces(f, c == 1 ? 2 : 1);
  return {a, b};
}

// positions: #V by 3; faces: #F by 3 vertex indices (each < #V). Throws std::invalid_argument
// when options.validate() is not empty.
VertexNormalsResult vertex_normals(const PositionsView& positions, const FacesView& faces,
                                   const VertexNormalsOptions& options);

// The same with the vertex graph already built (`edges` from vertex_graph_edges; empty: no filter).
VertexNormalsResult vertex_normals(const PositionsView& positions, const FacesView& faces,
                                   std::span<const std::uint32_t> edges, const VertexNormalsOptions& options);

}  // namespace sm::algo
