#pragma once
// Object-level Consistency Error (Polak, Zhang & Pi 2009), the paper's §9 measure, on any labelled
// elements (vertices, pixels); spec/segmentation.md SEG-30 … SEG-33.
//
// Ground truth G = {A_j}, segmentation S = {B_i}, |·| the total weight of a set:
//   E(G,S) = Σ_j [1 − Σ_i |A_j∩B_i| / |A_j∪B_i| · W_ji] · W_j,
//   W_ji   = δ̄(|A_j∩B_i|)·|B_i| / Σ_k δ̄(|A_j∩B_k|)·|B_k|,   W_j = |A_j| / Σ_l |A_l|,
//   OCE    = min(E(G,S), E(S,G)) ∈ [0, 1], 0 for identical partitions.
// Computed from the sparse contingency table (one pass over the elements), O(#elements + cells).
//
// Unlabelled elements (SEG-31): an element whose ground-truth label or segment label is negative
// is ignored entirely — it belongs to no A_j and no B_i and weighs nothing in either direction.
// Every non-negative label, 0 included, is an object. Elements of weight 0 count nowhere.

#include <cstddef>
#include <cstdint>
#include <array>
#include <span>
#include <string>
#include <vector>

namespace sm::algo {

struct OceResult {
  double oce = 0.0;           // min(E(G,S), E(S,G))
  double error_gs = 0.0;      // E(G,S): over-segmentation of the ground truth weighs here
  double error_sg = 0.0;      // E(S,G)
  std::size_t objects = 0;    // M: ground-truth labels among the counted elements
  std::size_t segments = 0;   // N: segment labels among the counted elements
  double counted_weight = 0;  // total weight of the counted elements
  std::string error;          // not empty: bad input (sizes differ, negative or non-finite weight)
};

// ground_truth, segmentation: one label per element. weight: empty (each element weighs 1) or
// one finite non-negative weight per element (e.g. a third of the incident face areas of a vertex).
// No counted element: OCE 0.
OceResult oce(std::span<const std::int32_t> ground_truth, std::span<const std::int32_t> segmentation,
              std::span<const double> weight = {});
// Boundary tolerance (SEG-34): the labels with every element within `rings` face rings of a
// label boundary set to −1 (unlabelled), so that OCE ignores them. Ring 1 is every vertex of a
// face whose vertices carry different labels; ring r + 1 adds the vertices of faces touching
// ring r. Faces index `labels`; an index out of range is skipped (callers check meshes first).
std::vector<std::int32_t> without_label_boundaries(std::span<const std::int32_t> labels,
                                                   std::span<const std::array<std::uint32_t, 3>> faces,
                                                   unsigned rings);

// The same on an image (width × height labels, row-major), for 2D OCE (spec/frames2d.md
// FR2D-32): ring 1 is every pixel with an 8-neighbour of another label (−1 included; the frame's
// edge is no boundary), ring r + 1 adds the 8-neighbours of ring r — every pixel within
// Chebyshev distance `rings` of a pixel labelled otherwise. Other sizes give the labels back.
std::vector<std::int32_t> without_label_boundaries(int width, int height, std::span<const std::int32_t> labels,
                                                   unsigned rings);

// The same for unsigned segment ids (supervertex or region ids), which are never unlabelled.
OceResult oce(std::span<const std::int32_t> ground_truth, std::span<const std::uint32_t> segmentation,
              std::span<const double> weight = {});

}  // namespace sm::algo
