#pragma once
// Felzenszwalb–Huttenlocher graph segmentation on the vertex graph of a mesh: vertex →
// supervertex (paper §5.1; spec/segmentation.md SEG-6 … SEG-14).
//
// Edge weight w = 1 − nᵢ·nⱼ over the edges of the faces. Edges are taken in increasing (w, edge
// id) order (a total order, so the result is deterministic and independent of the thread count);
// components A ≠ B over an edge w merge when w ≤ τ(A) and w ≤ τ(B), where τ = k for a
// single vertex and τ = w + k/|C| after the merge of C over w. A second pass over the same order
// joins every pair of components across an edge where either has fewer than `min_size` vertices.
//
// Modes:
//  - `paper` (default): the paper's user-facing parameters (smoothing 0.5, k 500, min size 20).
//    Normals area-weighted and bilateral-filtered (vertex_normals, paper flavour). Each undirected
//    edge once. Weights are scaled: the merge test runs on w' = weight_scale · w, so k is in units
//    of w' (SEG-9 says why the scale is kPaperWeightScale = 1000).
//  - `scannet`: ScanNet's public Segmentator exactly (defaults k 0.01, min size 20): its normals,
//    three directed edges per face (f₀,f₁), (f₀,f₂), (f₂,f₁) with duplicates, convex squaring
//    w ← w² when n_b·normalize(p_b − p_a) > 0, float arithmetic as there. Ties in w, which
//    std::sort leaves in an unspecified order there, are broken by edge id here.
//
// Supervertices are numbered 0 … S−1 in order of their smallest vertex index.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/rasterize.hpp"  // PositionsView, FacesView
#include "algorithms/vertex_normals.hpp"

namespace sm::algo {

enum class GraphSegmentationMode { paper, scannet };

// paper mode: w' = kPaperWeightScale · (1 − nᵢ·nⱼ) (SEG-9).
inline constexpr double kPaperWeightScale = 1000.0;

struct GraphSegmentationOptions {
  GraphSegmentationMode mode = GraphSegmentationMode::paper;
  double k = 500.0;             // FH threshold, in units of the mode's weight
  std::uint32_t min_size = 20;  // vertices; components below join a neighbour
  // paper mode only:
  double smoothing = 0.5;     // bilateral spatial σ, in mean edge lengths (0 = no filter)
  double normal_sigma = 0.5;  // bilateral range σ on |nᵢ − nⱼ|
  double weight_scale = kPaperWeightScale;
  // paper mode, with colours given: w' += color_weight · ‖cᵢ − cⱼ‖ (RGB levels 0–255), the image
  // algorithm's own edge weight beside the normals' (SEG-37); 0 = normals alone.
  double color_weight = 0.0;
  // paper mode: a convex edge (the normals diverge: (nᵢ − nⱼ)·(pᵢ − pⱼ) > 0) weighs w², a concave
  // one w (SEG-37) — objects meet their supports in concave creases, their own edges are convex.
  bool convex_squaring = false;
  // paper mode: k is the paper's for meshes at this mean edge length (metres) or finer; a coarser
  // mesh, each of whose vertices stands for (ℓ/ℓ_ref)² vertices of such a mesh, uses
  // k · (ℓ_ref/ℓ)² (SEG-37). 0 = k as given whatever the resolution (the paper's literal reading).
  double reference_edge_length = 0.0;
  int threads = 0;  // 0: as many as the machine has; the result never depends on it

  static GraphSegmentationOptions paper() { return {}; }
  // The graph of the `scan` segmentation (the segment command's default, SEG-37): the paper's,
  // with k referred to a 1 cm mean edge (the full-resolution meshes of its Table 1).
  static GraphSegmentationOptions scan() {
    GraphSegmentationOptions o;
    o.reference_edge_length = 0.01;
    return o;
  }
  static GraphSegmentationOptions scannet() {
    GraphSegmentationOptions o;
    o.mode = GraphSegmentationMode::scannet;
    o.k = 0.01;
    return o;
  }

  std::string validate() const;  // empty when valid
};

struct GraphSegmentationStats {
  std::size_t edges = 0;          // graph edges (directed with duplicates in scannet mode)
  std::size_t fh_components = 0;  // components after Felzenszwalb–Huttenlocher, before min_size
  std::size_t degenerate_faces = 0, fallback_vertices = 0;
  double mean_edge_length = 0;  // paper mode: over the undirected edges (metres)
  double k_used = 0;            // k after the resolution rule (SEG-37), in the mode's weight units
  // Wall seconds per phase.
  double edges_s = 0, normals_s = 0, sort_s = 0, union_find_s = 0, small_merge_s = 0, relabel_s = 0;
};

struct GraphSegmentationResult {
  std::vector<std::uint32_t> supervertex;  // #V: supervertex of each vertex, 0 … S−1
  std::uint32_t supervertex_count = 0;     // S
  NormalsMatrix normals;                   // #V by 3: the normals the weights came from
  GraphSegmentationStats stats;
};

// positions: #V by 3; faces: #F by 3 vertex indices (each < #V). Throws std::invalid_argument
// when options.validate() is not empty and std::length_error unless #V < 2³¹ and 3·#F < 2³²
// (callers' bugs: the command validates first). An unreferenced vertex is a supervertex of its own.
GraphSegmentationResult graph_segmentation(const PositionsView& positions, const FacesView& faces,
                                           const GraphSegmentationOptions& options);
// The same with per-vertex colours (#V by 3 sRGB, or 0 rows: none), which paper mode weighs by
// `color_weight` (SEG-37).
using VertexColorsView = Eigen::Ref<const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>>;
GraphSegmentationResult graph_segmentation(const PositionsView& positions, const FacesView& faces,
                                           const VertexColorsView& colors, const GraphSegmentationOptions& options);

}  // namespace sm::algo
