#pragma once
// A region: a group of supervertices, the unit annotators label (an object or part of one).

#include <string>

#include "model/ids.hpp"

namespace sm::model {

// What an annotator says about a region; its membership lives in the hierarchy.
struct RegionAnnotation {
  LabelId label = LabelId::none;  // none = unlabelled
  std::string note;

  bool operator==(const RegionAnnotation&) const = default;
};

struct RegionRecord {
  RegionId id = RegionId::none;
  RegionAnnotation annotation;

  bool operator==(const RegionRecord&) const = default;
};

}  // namespace sm::model
