#pragma once
// The automatic segmentation command (paper §5, spec/segmentation.md): graph-based
// supervertices, then MRF regions, recorded as one change that holds the whole result and the
// parameters used — replay never re-runs the algorithm.

#include <string>

#include "algorithms/graph_segmentation.hpp"
#include "algorithms/mrf_grouping.hpp"
#include "ops/carry_labels.hpp"
#include "ops/change_builder.hpp"

namespace sm::ops {

struct SegmentRequest {
  algo::GraphSegmentationOptions graph;
  algo::MrfGroupingOptions mrf;
  bool group_regions = true;  // false: one region per supervertex
  // SEG-40: the old regions' labels are carried onto the new regions by vertex majority;
  // false drops them (what `segment --discard-labels` asks for).
  bool keep_labels = true;

  std::string validate() const;
  // "mode=paper k=500 min_size=20 smoothing=0.5 gamma=0.5": what the change records.
  std::string describe() const;
};

// The per-vertex colours the MRF groups by, as a #V by 3 view: the mesh's own, or, for a mesh
// without colours, a uniform grey that carries no information (it groups by normals alone).
// Shared by segment and the §6 split.
class MrfColors {
 public:
  explicit MrfColors(const model::Mesh& mesh);
  Eigen::Map<const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>> view() const;

 private:
  const model::Mesh& mesh_;
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor> grey_;
};

struct SegmentReport {
  std::size_t supervertices = 0, regions = 0;
  CarriedLabels labels;  // without keep_labels: only labelled_before, the labels dropped
  double graph_seconds = 0, mrf_seconds = 0;
};

// Computes the segmentation of `b`'s document and adds it to `b` (a ReplaceSegmentation and the
// parameters as metadata "segmentation"). The old hierarchy's labels are carried onto the new
// regions (SEG-40) unless the request says to drop them.
Result<SegmentReport> segment(ChangeBuilder& b, const SegmentRequest& request);

}  // namespace sm::ops
