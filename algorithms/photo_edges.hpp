#pragma once
// The edge map of a colour frame, fixed so that alignment and its measure (spec/frames2d.md
// FR2D-15, FR2D-60) see the same edges in every version: Canny of the grey image after a
// Gaussian blur (algorithms/canny_edges), with the photo's black border masked — a real photo
// (ScanNet's colour frames) has a dark frame of a few pixels whose inner rim Canny finds as the
// strongest edge of the image, and which is no object's boundary.

#include <cstdint>
#include <vector>

#include "algorithms/canny_edges.hpp"
#include "algorithms/image.hpp"

namespace sm::algo {

// The dark frame of a photo: on each side, how many rows (columns) are dark.
struct PhotoBorder {
  int left = 0, top = 0, right = 0, bottom = 0;
  bool any() const { return left || top || right || bottom; }
};

// A side's outermost rows (columns) are dark while their mean grey is below `dark_grey` (32 of
// 255), at most 5 % of the side; a photo without such a frame gives 0 on that side.
PhotoBorder find_photo_border(const RgbImage& image, double dark_grey = 32);

struct EdgeMap {
  int width = 0, height = 0;
  std::vector<std::uint8_t> edges;  // 1 on an edge pixel, else 0 (none in the masked border)
  std::vector<std::uint8_t> valid;  // 1 where the photo shows the scene: outside the border's mask
  std::vector<float> distance;      // Euclidean distance of each pixel to the nearest edge pixel (large when none)
  PhotoBorder border;
  int margin = 0;                   // pixels masked beyond the dark rows (the blur's and Sobel's reach)

  bool is_valid(int x, int y) const { return valid[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] != 0; }
};

// Canny (`options`) of `image`; edges in the border's rows and `margin` pixels beyond them are
// dropped and those pixels marked invalid. margin = ⌈3σ⌉ + 1 of the scaled blur σ (the rim's
// edge lies within the blur's reach of the dark rows), 0 when there is no border.
EdgeMap photo_edges(const RgbImage& image, const CannyOptions& options);

// The distance transform alone (what photo_edges fills in), for edge images from elsewhere.
std::vector<float> edge_distance(int width, int height, const std::vector<std::uint8_t>& edges);

}  // namespace sm::algo
