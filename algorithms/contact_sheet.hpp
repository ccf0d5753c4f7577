#pragma once
// A contact sheet: small pictures in a grid, each with a caption underneath, so that a whole
// dataset can be looked over at a glance (spec/dataset.md, DS-24). A tile without a picture
// (its scene failed) is drawn as a marked placeholder, so that a failure stands out.

#include <string>
#include <vector>

#include "algorithms/image.hpp"

namespace sm::algo {

struct ContactSheetTile {
  const RgbImage* image = nullptr;  // null: a placeholder
  std::string caption;
  bool failed = false;              // a red frame and caption
};

struct ContactSheetOptions {
  int tile_width = 320, tile_height = 240;  // pictures are scaled to fit, keeping their aspect
  int columns = 0;                          // 0: about square
  int caption_height = 22;
  int gap = 6;

  std::string validate() const;
};

RgbImage contact_sheet(const std::vector<ContactSheetTile>& tiles, const ContactSheetOptions& options);

}  // namespace sm::algo
