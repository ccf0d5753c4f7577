#include "ops/scannet_categories.hpp"

namespace sm::ops {

namespace {

// Rows of scannetv2-labels.combined.tsv (id, raw_category, nyu40id) for the generator's categories.
constexpr ScannetCategory kCategories[] = {
    {"book", 22, 23},      {"books", 22, 23},      {"bookshelf", 18, 10},     {"box", 26, 29},
    {"cabinet", 7, 3},     {"ceiling", 41, 22},    {"chair", 2, 5},           {"coffee table", 24, 7},
    {"cup", 130, 40},      {"desk", 9, 14},        {"door", 5, 8},            {"floor", 3, 2},
    {"keyboard", 46, 40},  {"lamp", 28, 35},       {"monitor", 19, 40},       {"office chair", 10, 5},
    {"picture", 15, 11},   {"pillow", 13, 18},     {"plant", 40, 40},         {"sofa", 1313, 6},
    {"table", 4, 7},       {"trash can", 56, 39},  {"wall", 1, 1},            {"whiteboard", 52, 30},
    {"window", 16, 9},
};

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
  for (const auto& c : kCategories)
    if (c.raw_category == raw_category) return c;
  return std::nullopt;
}

std::array<std::uint8_t, 3> nyu40_color(int nyu40_id) {
  return nyu40_id >= 0 && nyu40_id <= 40 ? kPalette[nyu40_id] : kPalette[0];
}

}  // namespace sm::ops
