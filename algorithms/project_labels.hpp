#pragma once
// Projection of per-vertex labels into a frame (paper §8, first step): the mesh rasterized from
// the frame's camera (depth-tested by the z-buffer), each pixel taking the label of the seen
// face's vertex nearest to the pixel's surface point — the rule the generator's ground-truth
// masks follow (spec/generator.md GEN-F3), so a perfect camera reproduces them exactly.

#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/rasterize.hpp"

namespace sm::algo {

struct ProjectedLabels {
  int width = 0, height = 0;
  std::vector<std::int32_t> labels;  // per pixel; −1 where no surface is seen
  std::vector<float> depth;          // rendered camera z in metres; 0 where no surface
};

// label_of_vertex: one per vertex of `positions` (negative = unlabelled). `chunks` as for
// rasterize (computed once per mesh).
ProjectedLabels project_labels(const PositionsView& positions, const FacesView& faces,
                               std::span<const std::int32_t> label_of_vertex, const RasterOptions& options,
                               const FaceChunks* chunks = nullptr);

}  // namespace sm::algo
