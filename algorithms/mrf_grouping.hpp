#pragma once
// MRF grouping of supervertices into regions (paper §5.2) and the §6 split (MRF re-run on a
// subset with two supervertices forced apart); spec/segmentation.md SEG-16 … SEG-26.
//
// Nodes are supervertices with their mean colour c̄ (RGB / 255) and mean normal n̄ (normalised);
// edges join supervertices that share a mesh edge. Energy of a labelling L (classes = labels):
//   E(L) = Σ_classes Σ_{i∈class} [−log G(c̄ᵢ; μᶜ, Σᶜ) − log G(n̄ᵢ; μⁿ, Σⁿ)] + γ Σ_{(i,j)} wᵢⱼ ψ(lᵢ, lⱼ),
//   ψ = −1 for equal labels, +1 otherwise; wᵢⱼ = 1 (the paper) or the shared boundary relative to
//   the mean boundary. Each class's Gaussian has the sample mean of its members and the covariance
//   Σ = (M + κσ²I) / (n + κ) (M the members' scatter, n their number): shrunk towards σ²I by κ
//   pseudo-observations, so that a class of one supervertex has a finite, non-degenerate
//   likelihood (SEG-18).
// Optimiser (deterministic, SEG-20): greedy merging of adjacent classes in order of energy decrease
// (a heap of each class's best merge, re-scored lazily after each merge) until no merge lowers E,
// then ICM sweeps in which single supervertices move to a neighbouring or a new class; repeated
// while ICM moves anything.
// Regions are the connected parts of the final classes, numbered by their smallest node.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/rasterize.hpp"  // PositionsView, FacesView

namespace sm::algo {

using ColorsView = Eigen::Ref<const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>>;
using NormalsView = PositionsView;  // #V by 3 float

// Supervertex adjacency as CSR: the neighbours of s are neighbour[offsets[s] … offsets[s+1]),
// ascending; boundary[k] counts the face sides between s and neighbour[k] (an interior mesh edge
// on the boundary counts twice, once per face).
struct SupervertexGraph {
  std::vector<std::uint32_t> offsets;  // S + 1
  std::vector<std::uint32_t> neighbour;
  std::vector<std::uint32_t> boundary;
};

// Mean colour, mean normal and size of each supervertex.
struct SupervertexFeatures {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> color;   // S by 3, RGB in [0, 1]
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> normal;  // S by 3, unit (0 if they cancel)
  std::vector<std::uint32_t> size;                                    // vertices per supervertex
};

struct MrfGroupingOptions {
  double gamma = 0.5;           // Potts weight γ (paper: 0.5; the §6 split uses a small one)
  double color_sigma = 0.3;     // σ of the prior covariance for colour (RGB in [0, 1])
  double normal_sigma = 0.5;    // σ of the prior covariance for normals (unit vectors)
  double prior_strength = 3.0;  // κ: pseudo-observations of the prior covariance
  // Defaults measured in spec/segmentation.md SEG-19: both weightings on.
  bool boundary_weighted = true;   // wᵢⱼ ∝ shared boundary (relative to the mean) instead of 1
  bool size_weighted = true;       // a node's unary weighs its vertex count relative to the mean
  // Contrast-sensitive Potts (SEG-38): wᵢⱼ ×= exp(−‖c̄ᵢ − c̄ⱼ‖² / (2σ²)) with σ = contrast_sigma
  // (RGB in [0, 1]); 0 = the paper's plain Potts.
  double contrast_sigma = 0.0;
  int max_rounds = 4;              // greedy + ICM rounds
  int icm_sweeps = 5;              // per round, at most
  // Group only these supervertices (empty: all); edges leaving the subset are ignored.
  std::vector<std::uint32_t> subset;
  // §6 split: these two supervertices (in the subset) end in different regions (ψ = 10⁹ for
  // equal labels, −1 otherwise, SEG-24).
  std::optional<std::array<std::uint32_t, 2>> must_separate;
  // SEG-28: at most this many classes (0: no limit). Greedy merging goes on, best ΔE first even
  // when it raises E, until the limit is reached, and ICM opens no new class. The split sets 2:
  // the region divides in two along the cheapest cut between the stroke's ends.
  std::size_t max_classes = 0;

  // The grouping of the `scan` segmentation (SEG-38, the default of the segment command):
  // colour prior σc 0.1 (a real scan's colour spread within one supervertex), contrast-sensitive
  // Potts σ 0.05, γ 1 — coplanar neighbours of another colour (curtain on wall) stay apart.
  static MrfGroupingOptions scan() {
    MrfGroupingOptions o;
    o.color_sigma = 0.1;
    o.contrast_sigma = 0.05;
    o.gamma = 1.0;
    return o;
  }

  std::string validate() const;  // empty when valid
};

struct MrfGroupingResult {
  // Region of each node: of subset[k] at k when a subset is given, else of supervertex k.
  std::vector<std::uint32_t> region;
  std::uint32_t region_count = 0;
  double energy = 0.0;  // E of the returned regions (each region its own class)
  std::size_t merges = 0, icm_moves = 0, rounds = 0;
  std::size_t evaluations = 0;  // class-pair and move energy evaluations (work done)
  std::string error;  // not empty: inconsistent input (ids out of range, sizes differ)
};

// faces: #F by 3; supervertex: #V, each < count.
SupervertexGraph supervertex_adjacency(const FacesView& faces, std::span<const std::uint32_t> supervertex,
                                       std::uint32_t count);

// normals: #V by 3; colors: #V by 3; supervertex: #V, each < count.
SupervertexFeatures supervertex_features(const NormalsView& normals, const ColorsView& colors,
                                         std::span<const std::uint32_t> supervertex, std::uint32_t count);

// Features and adjacency of `subset` only, from one pass over the faces (the §6 split on a
// large mesh, SEG-27): full-size arrays (S rows, S + 1 offsets) filled for the subset's
// supervertices alone — the rest have size 0 and no neighbours. A subset supervertex's normal is
// the normalised sum of the area-weighted normals of the faces around its vertices (no bilateral
// smoothing: a split works on one region); its colour the mean of its vertices' colours.
// positions: #V by 3; colors: #V by 3; supervertex: #V, each < count; subset ids < count.
std::pair<SupervertexFeatures, SupervertexGraph> subset_supervertex_problem(
    const PositionsView& positions, const FacesView& faces, const ColorsView& colors,
    std::span<const std::uint32_t> supervertex, std::uint32_t count, std::span<const std::uint32_t> subset);

// From precomputed features and graph (what the interactive split reuses).
MrfGroupingResult mrf_grouping(const SupervertexFeatures& features, const SupervertexGraph& graph,
                               const MrfGroupingOptions& options);

// Everything from the mesh arrays.
MrfGroupingResult mrf_grouping(const FacesView& faces, const NormalsView& normals, const ColorsView& colors,
                               std::span<const std::uint32_t> supervertex, std::uint32_t count,
                               const MrfGroupingOptions& options);

}  // namespace sm::algo
