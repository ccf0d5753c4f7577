#pragma once
// Re-segmenting an annotated document keeps its annotation (spec/segmentation.md SEG-40): each
// new region takes the label its vertices carried before, by vertex majority.

#include <cstdint>
#include <span>
#include <vector>

#include "model/document.hpp"

namespace sm::ops {

struct CarriedLabels {
  std::size_t labelled_before = 0, labelled_after = 0;   // labelled regions, old and new
  std::uint64_t labelled_vertices = 0, kept_vertices = 0;  // vertices labelled before; of those, with the same label after
};

// Fills `annotations` (one per new region) from `before`'s regions. A new region takes the label
// covering most of its vertices in `before` — "unlabelled" competes like any label, so a wall
// that swallowed a small labelled picture stays unlabelled — and the note of the old region
// that gave that label most of those vertices. Ties go to the smaller label id, then region id.
// `supervertex_of_vertex` and `region_of_supervertex` describe the new hierarchy.
CarriedLabels carry_labels(const model::Document& before, std::span<const model::SupervertexIndex> supervertex_of_vertex,
                           std::span<const std::uint32_t> region_of_supervertex,
                           std::vector<model::RegionAnnotation>& annotations);

}  // namespace sm::ops
