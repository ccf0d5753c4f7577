#pragma once
// The colours the GPU holds, kept on the CPU too, so that after a change only the vertices
// whose colour really changed are re-uploaded (a merge recolours one region, not the scene).
// Colours come from ops::vertex_colors, the same as the CLI's renders and PLY exports.

#include <cstddef>
#include <memory>
#include <vector>

#include "ops/vertex_colors.hpp"

namespace sm::app {

// A run of consecutive vertices [first, first + count).
struct VertexRange {
  std::size_t first = 0, count = 0;
};

class VertexColorCache {
 public:
  // Recomputes the colours; returns the runs that differ from before (all of them when the mode
  // or the vertex count changed). Runs closer than `gap` vertices are joined (fewer uploads).
  std::vector<VertexRange> update(const model::Document& doc, ops::ColorBy by, std::size_t gap = 256);
  const std::vector<model::Rgb8>& colors() const { return colors_; }
  void invalidate() {
    colors_.clear();
    sv_colors_.clear();
    segmentation_ = nullptr;
    adjacency_of_ = nullptr;
  }

 private:
  std::vector<model::Rgb8> colors_;
  std::vector<model::Rgb8> sv_colors_;  // per supervertex, in the modes that colour by it
  std::shared_ptr<const model::Segmentation> segmentation_;  // the hierarchy sv_colors_ belong to (held: no reuse of its address)
  ops::ColorBy by_ = ops::ColorBy::rgb;
  // The region palette's supervertex adjacency (REF-54), computed once per segmentation.
  ops::SupervertexAdjacency adjacency_;
  std::shared_ptr<const model::Segmentation> adjacency_of_;
};

}  // namespace sm::app
