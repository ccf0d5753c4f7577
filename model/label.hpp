#pragma once
// A semantic label (object type) that regions carry.

#include <optional>
#include <string>

#include "model/ids.hpp"
#include "model/mesh.hpp"

namespace sm::model {

struct Label {
  LabelId id = LabelId::none;
  std::string name;                     // unique within a document, non-empty (INV-7)
  Rgb8 color{128, 128, 128};
  std::optional<int> nyu40_id;          // NYU Depth v2 40-class id, 1 … 40 (0: unannotated)
  std::optional<int> scannet_id;        // id column of the ScanNet label TSV

  bool operator==(const Label&) const = default;
};

}  // namespace sm::model
