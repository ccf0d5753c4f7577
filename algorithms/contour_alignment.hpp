#pragma once
// Contour alignment of one frame (paper §8): the projected objects' contours, traced in order
// (Moore), are moved onto the Canny edges of the colour image by the contour DP — local shape
// (χ² of 16-bin orientation histograms in 21 × 21 windows), continuity (κ₁) and smoothness (κ₂),
// each switchable for Table 3 — and filled back into a label image where neighbouring objects
// stay disjoint (spec/frames2d.md FR2D-10 … FR2D-16).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "algorithms/canny_edges.hpp"
#include "algorithms/photo_edges.hpp"
#include "algorithms/supported_changes.hpp"

namespace sm::algo {

// Where a contour point's candidates come from (FR2D-14): the k edge pixels nearest to it within
// δ (the paper), or the edges its normal crosses within the reach of a change, nearest first.
enum class CandidateSearch { normal, nearest };

struct ContourAlignmentOptions {
  CandidateSearch search = CandidateSearch::normal;
  bool local_shape = true;  // the χ² term (off: every candidate costs the same)
  bool continuity = true;   // the κ₁ term
  bool smoothness = true;   // the κ₂ term
  double kappa1 = 0.1;      // per pixel of a 640-wide image
  double kappa2 = 3.0;
  int candidates = 30;                  // k nearest edge points per contour point
  double search_radius_fraction = 0.1;  // δ, as a fraction of the larger image side
  int window = 21;                      // histogram window side at 640 × 480, scaled with the image
  int bins = 16;
  int contour_step = 1;                 // align every n-th contour point (pixels at 640 wide)
  std::size_t min_component_pixels = 30;  // smaller parts of an object stay as projected
  // Keep an object as projected unless its aligned outline lies nearer the edges than its
  // projected outline (mean distance to the nearest edge pixel, FR2D-18): a safeguard against
  // outlines the DP pulled onto the wrong edges.
  bool edge_gate = true;
  // Keep a change of the labels only where the edges support it, piece by piece of the outline
  // (FR2D-21 … FR2D-24, algorithms/supported_changes); off: every aligned outline as filled.
  bool keep_supported = true;
  SupportedChangeOptions supported;
  CannyOptions canny;

  std::string validate() const;  // empty when valid
};

struct ContourAlignmentResult {
  std::vector<std::int32_t> labels;  // width × height, object ≥ 0 or −1 (void)
  std::size_t objects = 0, contours = 0, contour_points = 0;
  std::size_t gated = 0;  // objects kept as projected by the edge gate
  SupportedChangeReport supported;  // what keep_supported kept and reverted
};

// `labels`: width × height, object index ≥ 0 or −1 (void). `edges`: width × height, non-zero on
// an edge (canny_edges of the colour image). Other sizes give the labels back unchanged.
ContourAlignmentResult align_contours(int width, int height, std::span<const std::int32_t> labels,
                                      std::span<const std::uint8_t> edges, const ContourAlignmentOptions& options);
// The same on a photo's edge map (photo_edges: its dark border masked, the distances at hand).
ContourAlignmentResult align_contours(std::span<const std::int32_t> labels, const EdgeMap& edges,
                                      const ContourAlignmentOptions& options);

}  // namespace sm::algo
