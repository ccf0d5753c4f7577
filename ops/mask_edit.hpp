#pragma once
// Editing a frame's mask by hand (spec/frames2d.md FR2D-20): a polygon or a brush stroke set
// to one region (or erased to void), recorded as a PaintMask of the tiles it touched — so it
// undoes, redoes, diffs and merges per tile like every other edit.

#include <vector>

#include "algorithms/contour_trace.hpp"
#include "ops/change_builder.hpp"

namespace sm::ops {

struct MaskEdit {
  std::size_t frame = 0;                 // position in capture order
  RegionId region = RegionId::none;      // none: erase
  enum class Shape { polygon, brush } shape = Shape::polygon;
  std::vector<algo::PixelPoint> points;  // polygon vertices or brush path, pixels
  int radius = 5;                        // brush radius, pixels

  std::string validate() const;
};

// Adds the edit to `b` (a frame without a mask gets an empty one first); returns the pixels
// that changed value.
Result<std::size_t> edit_mask(ChangeBuilder& b, const MaskEdit& edit);

}  // namespace sm::ops
