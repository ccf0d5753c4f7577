#pragma once
// Who last touched what (spec/merge.md MRG-40): for each region and label of the current
// document, the change that last changed it — through a merge, the other side's change that did.

#include <string>
#include <vector>

#include "ops/history.hpp"

namespace sm::ops {

struct BlameLine {
  std::string entity;  // "region 0123…" or "label chair"
  RegionId region = RegionId::none;
  LabelId label = LabelId::none;
  std::string change_id, author, title;
  std::int64_t time_ms = 0;
  std::size_t change_index = 0;  // in the history's changes (the merge change when via_merge)
  bool via_merge = false;        // the change is one a merge brought in
};

// Regions ascending by id, then labels ascending by id.
std::vector<BlameLine> blame(const History& history);

}  // namespace sm::ops
