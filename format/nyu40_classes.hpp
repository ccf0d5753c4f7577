#pragma once
// The NYU Depth v2 40-class names (ScanNet's `nyu40class` column, spelling included:
// "refridgerator"), for SceneNN's `nyu_class` attribute.

#include <optional>
#include <string>
#include <string_view>

namespace sm::format {

// The class name of an NYU40 id 1 … 40; empty for anything else.
std::string_view nyu40_class_name(int nyu40_id);

struct Nyu40Match {
  std::optional<int> id;       // absent: the name is no NYU40 class (nor a known variant)
  std::string_view canonical;  // the class name it was read as
  bool remapped = false;       // a variant SceneNN writes ("prop", "fridge", "furniture", "structure")
};

Nyu40Match nyu40_class_of(std::string_view name);

}  // namespace sm::format
