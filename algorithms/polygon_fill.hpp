#pragma once
// Pixels a mask edit covers: the inside of a polygon, or a round brush dragged along a path.

#include <string>
#include <vector>

#include "algorithms/contour_trace.hpp"

namespace sm::algo {

// Pixel centres inside the polygon (vertices in pixels, closed implicitly), its outline
// included, clipped to width × height; row-major order, each once.
std::vector<PixelPoint> polygon_pixels(int width, int height, const std::vector<PixelPoint>& polygon);

// Pixels within `radius` of the polyline through `path` (one point: a dab), clipped likewise.
std::vector<PixelPoint> brush_pixels(int width, int height, const std::vector<PixelPoint>& path, int radius);

}  // namespace sm::algo
