#pragma once
// Moore-neighbour tracing (paper §8, after Narappanawar et al.): the outer boundary of each
// 8-connected component of a binary image, as an ordered closed sequence of boundary pixels.
// The DP of contour alignment needs this order: it runs along the contour.

#include <cstdint>
#include <span>
#include <vector>

namespace sm::algo {

struct PixelPoint {
  int x = 0, y = 0;
  bool operator==(const PixelPoint&) const = default;
};

// One closed outer contour: consecutive points (and the last and the first) are 8-neighbours;
// the walk is clockwise on screen (y down) and starts at the component's first pixel in raster
// order. A one-pixel component gives one point. Thin parts are walked out and back, so a pixel
// may appear more than once.
using Contour = std::vector<PixelPoint>;

// `inside`: width × height, row-major, non-zero = in the shape. Components smaller than
// `min_pixels` are skipped. Contours come in the raster order of their start pixels.
std::vector<Contour> trace_outer_contours(int width, int height, std::span<const std::uint8_t> inside,
                                          std::size_t min_pixels = 1);

}  // namespace sm::algo
