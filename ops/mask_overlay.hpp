#pragma once
// A picture of a frame's mask (spec/frames2d.md FR2D-41): the colour image with each region's
// pixels tinted by the region's colour (or its label's) and the mask's boundaries drawn — what
// `mask overlay` writes and the walk-through shows.

#include "algorithms/image.hpp"
#include "model/document.hpp"
#include "ops/vertex_colors.hpp"

namespace sm::ops {

struct OverlayRequest {
  std::size_t frame = 0;
  ColorBy color_by = ColorBy::region;  // region or label
  double opacity = 0.5;
};

// `color`: the frame's colour image (width 0: a black background). The frame needs a mask.
Result<algo::RgbImage> mask_overlay(const model::Document& doc, const OverlayRequest& request, const algo::RgbImage& color);

}  // namespace sm::ops
