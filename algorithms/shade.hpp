#pragma once
// Turns a rasterized view into a picture: per-vertex colours looked up or interpolated at each
// pixel, with light shading from the face normal so that shapes read in 3D.

#include <array>
#include <span>

#include "algorithms/image.hpp"
#include "algorithms/rasterize.hpp"

namespace sm::algo {

struct ShadeOptions {
  bool interpolate = true;   // false: the nearest vertex's colour (crisp id boundaries)
  double lighting = 0.35;    // 0: flat colours; 1: full Lambert term
  std::array<std::uint8_t, 3> background{255, 255, 255};
};

// colors: #V entries of RGB.
RgbImage shade(const RasterResult& raster, const PositionsView& positions, const FacesView& faces,
               std::span<const std::array<std::uint8_t, 3>> colors, const Camera& camera, const ShadeOptions& options);

}  // namespace sm::algo
