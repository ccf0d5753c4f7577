#pragma once
// Pixels a mask edit covers: the inside of a polygon, or a round brush dragged along a path.

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/contour_trace.hpp"

namespace sm::algo {

// Marks (sets to `value`) the pixels of `canvas` (width × height, row-major) whose centres lie
// inside the polygon by the non-zero winding rule, its outline included, clipped. A polygon
// that crosses itself — an aligned contour that doubles back — is filled, not hollowed out as
// the even-odd rule would.
void fill_polygon(std::uint8_t* canvas, int width, int height, const std::vector<PixelPoint>& polygon, std::uint8_t value = 1);

// Pixel centres inside the polygon (vertices in pixels, closed implicitly), its outline
// included, clipped to width × height; row-major order, each once.
std::vector<PixelPoint> polygon_pixels(int width, int height, const std::vector<PixelPoint>& polygon);

// Pixels within `radius` of the polyline through `path` (one point: a dab), clipped likewise.
std::vector<PixelPoint> brush_pixels(int width, int height, const std::vector<PixelPoint>& path, int radius);

}  // namespace sm::algo
