#pragma once
// Real-photo clutter for rendered frames (spec/generator.md GEN-F8): what makes contour
// alignment fail on real photos, painted onto a generated colour frame so that tests catch
// those failures without real data — edges inside objects (tiled and textured floors, book
// spines, curtain folds and picture frames on the walls), edges that are no boundary (specular
// highlights), and a camera's defects (an exposure change, motion blur, sensor noise, a black
// border). Object boundaries stay where the renderer put them: the ground truth is unchanged.

#include <Eigen/Geometry>

#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/image.hpp"
#include "algorithms/rasterize.hpp"

namespace sm::algo {

// What a surface gets, by the category of the object it belongs to.
enum class ClutterSurface : std::uint8_t { plain, floor, wall, books };

struct PhotoClutterOptions {
  std::uint64_t seed = 1;  // with the frame's index: the same frame gets the same clutter
  double tile_size_m = 0.4;        // floor tiles (grout lines 1 cm wide), world metres
  int curtains = 2, pictures = 3;  // on the walls
  int highlights = 4;              // specular spots
  double max_exposure_change = 0.3;  // gain in [1 − x, 1 + x]
  double max_motion_blur = 4;        // px at 640 wide, a random direction
  double noise_sigma = 3;            // grey levels
  double border = 5;                 // px at 640 wide (ScanNet's 1296-wide photos: about 10)
};

// `instance`: per pixel the instance seen (−1: nothing), `depth`: rendered camera z (0: nothing),
// both of `image`'s size; `surface_of_instance[i]` for every instance i; `room`: the room's
// interior box (walls are its sides); `frame` picks the frame's own random draws.
void add_photo_clutter(RgbImage& image, std::span<const std::int32_t> instance, std::span<const float> depth,
                       std::span<const ClutterSurface> surface_of_instance, const Camera& camera,
                       const Eigen::AlignedBox3d& room, std::size_t frame, const PhotoClutterOptions& options);

}  // namespace sm::algo
