#pragma once
// The true boundaries of a colour frame for contour alignment (paper §8): Canny edges of its
// grey image (OpenCV), after a light Gaussian blur that keeps sensor noise from breaking them.

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/image.hpp"

namespace sm::algo {

struct CannyOptions {
  double low = 40, high = 100;  // hysteresis thresholds on the gradient magnitude (L2, 8-bit grey)
  double blur_sigma = 1.0;      // pixels at 640 wide, scaled with the image; 0: no blur
  int aperture = 3;             // Sobel aperture: 3, 5 or 7

  std::string validate() const;  // empty when valid
};

// width × height bytes, 1 on an edge pixel, else 0.
std::vector<std::uint8_t> canny_edges(const RgbImage& image, const CannyOptions& options);

}  // namespace sm::algo
