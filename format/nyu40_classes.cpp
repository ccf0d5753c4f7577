#include "format/nyu40_classes.hpp"

#include <array>
#include <utility>

namespace sm::format {

namespace {

constexpr std::array<std::string_view, 41> kNames = {
    "",           "wall",          "floor",      "cabinet",        "bed",          "chair",       "sofa",
    "table",      "door",          "window",     "bookshelf",      "picture",      "counter",     "blinds",
    "desk",       "shelves",       "curtain",    "dresser",        "pillow",       "mirror",      "floor mat",
    "clothes",    "ceiling",       "books",      "refridgerator",  "television",   "paper",       "towel",
    "shower curtain", "box",       "whiteboard", "person",         "night stand",  "toilet",      "sink",
    "lamp",       "bathtub",       "bag",        "otherstructure", "otherfurniture", "otherprop",
};

// Spellings in SceneNN's XML that consumers map onto NYU40 classes.
constexpr std::pair<std::string_view, int> kVariants[] = {
    {"prop", 40}, {"fridge", 24}, {"furniture", 39}, {"structure", 38}, {"refrigerator", 24},
};

}  // namespace

std::string_view nyu40_class_name(int nyu40_id) {
  return nyu40_id >= 1 && nyu40_id <= 40 ? kNames[static_cast<std::size_t>(nyu40_id)] : std::string_view();
}

Nyu40Match nyu40_class_of(std::string_view name) {
  for (int i = 1; i <= 40; ++i)
    if (kNames[static_cast<std::size_t>(i)] == name) return {i, kNames[static_cast<std::size_t>(i)], false};
  for (const auto& [variant, id] : kVariants)
    if (variant == name) return {id, kNames[static_cast<std::size_t>(id)], true};
  return {};
}

}  // namespace sm::format
