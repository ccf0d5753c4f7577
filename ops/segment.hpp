#pragma once
// The automatic segmentation command (paper §5, spec/segmentation.md): graph-based
// supervertices, then MRF regions, recorded as one change that holds the whole result and the
// parameters used — replay never re-runs the algorithm.

#include <string>

#include "algorithms/graph_segmentation.hpp"
#include "algorithms/mrf_grouping.hpp"
#include "ops/change_builder.hpp"

namespace sm::ops {

struct SegmentRequest {
  algo::GraphSegmentationOptions graph;
  algo::MrfGroupingOptions mrf;
  bool group_regions = true;  // false: one region per supervertex

  std::string validate() const;
  // "mode=paper k=500 min_size=20 smoothing=0.5 gamma=0.5": what the change records.
  std::string describe() const;
};

struct SegmentReport {
  std::size_t supervertices = 0, regions = 0;
  double graph_seconds = 0, mrf_seconds = 0;
};

// Computes the segmentation of `b`'s document and adds it to `b` (a ReplaceSegmentation and the
// parameters as metadata "segmentation"). Region annotations of the old hierarchy are dropped.
Result<SegmentReport> segment(ChangeBuilder& b, const SegmentRequest& request);

}  // namespace sm::ops
