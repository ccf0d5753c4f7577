#pragma once
// ScanNet's label vocabulary for the categories scenemark itself produces (the synthetic
// scenes): raw category → ScanNet v2 label-map id and NYU40 class, and ScanNet's NYU40 colour
// palette. Reading arbitrary label TSVs belongs to the ScanNet importer.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace sm::ops {

struct ScannetCategory {
  std::string_view raw_category;  // the unique key of scannetv2-labels.combined.tsv
  int scannet_id;                 // its `id` column
  int nyu40_id;                   // its `nyu40id` column
};

std::optional<ScannetCategory> scannet_category(std::string_view raw_category);

// ScanNet's create_color_palette(): colour of NYU40 class 0 … 40 (0 = unannotated).
std::array<std::uint8_t, 3> nyu40_color(int nyu40_id);

}  // namespace sm::ops
