#pragma once
// A legend box (colour swatch + name per entry) drawn into the top-left corner of an image.

#include <array>
#include <string>
#include <vector>

#include "algorithms/image.hpp"

namespace sm::algo {

struct LegendEntry {
  std::string name;
  std::array<std::uint8_t, 3> color;
};

void draw_legend(RgbImage& image, const std::vector<LegendEntry>& entries);

}  // namespace sm::algo
