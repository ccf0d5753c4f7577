#pragma once
// Interactive refinement (paper §6): merge, extract, split and label, each adding to one
// ChangeBuilder (one undoable change per command). The app and the CLI call these; they read
// the hierarchy, never recompute supervertices. spec/refine.md REF-10 … REF-25.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ops/change_builder.hpp"

namespace sm::ops {

// REF-10: the regions become one. The first keeps its id; the merged region keeps the first
// region's annotation if it is labelled, else the first labelled one's (in the given order).
// Needs at least two distinct existing regions.
Result<RegionId> merge_regions(ChangeBuilder& b, std::span<const RegionId> regions);

// REF-11: the supervertices — all of one region, but not all of it — leave it as a new region
// with the same annotation.
Result<RegionId> extract_supervertices(ChangeBuilder& b, std::span<const model::SupervertexIndex> supervertices);

// REF-12: §6 split. The MRF of §5.2 runs again on the region's supervertices alone, with a small
// γ, and the supervertices under the stroke's ends forced into different classes.
struct SplitRequest {
  model::SupervertexIndex first = 0, last = 0;  // under the stroke's first and last points
  double gamma = 0.05;
  std::string validate() const;
};
struct SplitReport {
  RegionId region = RegionId::none;  // the region split; it keeps the part holding `first`
  std::vector<RegionId> created;     // the other parts, in order of their smallest supervertex
  std::size_t supervertices = 0;     // of the region before the split
};
Result<SplitReport> split_region(ChangeBuilder& b, const SplitRequest& request);

// REF-13: label (LabelId::none clears it) and optional note of a region.
Status label_region(ChangeBuilder& b, RegionId region, LabelId label, std::optional<std::string> note = {});

}  // namespace sm::ops
