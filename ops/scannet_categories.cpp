#include "ops/scannet_categories.hpp"

#include <algorithm>

namespace sm::ops {

namespace {

constexpr std::array<std::uint8_t, 3> kPalette[41] = {
    {0, 0, 0},       {174, 199, 232}, {152, 223, 138}, {31, 119, 180},  {255, 187, 120}, {188, 189, 34},
    {140, 86, 75},   {255, 152, 150}, {214, 39, 40},   {197, 176, 213}, {148, 103, 189}, {196, 156, 148},
    {23, 190, 207},  {178, 76, 76},   {247, 182, 210}, {66, 188, 102},  {219, 219, 141}, {140, 57, 197},
    {202, 185, 52},  {51, 176, 203},  {200, 54, 131},  {92, 193, 61},   {78, 71, 183},   {172, 114, 82},
    {255, 127, 14},  {91, 163, 138},  {153, 98, 156},  {140, 153, 101}, {158, 218, 229}, {100, 125, 154},
    {178, 127, 135}, {120, 185, 128}, {146, 111, 194}, {44, 160, 44},   {112, 128, 144}, {96, 207, 209},
    {227, 119, 194}, {213, 92, 176},  {94, 106, 211},  {82, 84, 163},   {100, 85, 144},
};

}  // namespace

std::optional<ScannetCategory> scannet_category(std::string_view raw_category) {
  const ScannetCategory* const end = kScannetV2LabelMap + kScannetV2LabelMapSize;
  const ScannetCategory* it = std::lower_bound(kScannetV2LabelMap, end, raw_category,
                                               [](const ScannetCategory& c, std::string_view key) { return c.raw_category < key; });
  if (it == end || it->raw_category != raw_category) return std::nullopt;
  return *it;
}

std::array<std::uint8_t, 3> nyu40_color(int nyu40_id) {
  return nyu40_id >= 0 && nyu40_id <= 40 ? kPalette[nyu40_id] : kPalette[0];
}

}  // namespace sm::ops
