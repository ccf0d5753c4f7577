#pragma once
// The automatic segmentation command (paper §5, spec/segmentation.md): graph-based
// supervertices, then MRF regions, recorded as one change that holds the whole result and the
// parameters used — replay never re-runs the algorithm.

#include <optional>
#include <string>
#include <string_view>

#include "algorithms/graph_segmentation.hpp"
#include "algorithms/mrf_grouping.hpp"
#include "ops/carry_labels.hpp"
#include "ops/change_builder.hpp"

namespace sm::ops {

// The segmentation modes of the segment command (spec/segmentation.md SEG-39):
//  - `scan` (default): the paper's graph segmentation with its k referred to the resolution of
//    the paper's meshes (GraphSegmentationOptions::scan(), SEG-37), grouped by the
//    colour-contrast MRF (MrfGroupingOptions::scan(), SEG-38) — right on real scans;
//  - `paper`: the paper's literal parameters (smoothing 0.5, k 500, min size 20, γ 0.5);
//  - `scannet`: ScanNet's Segmentator supervertices grouped by the paper's MRF.
enum class SegmentMode { scan, paper, scannet };
std::optional<SegmentMode> segment_mode(std::string_view name);  // "scan" | "paper" | "scannet"
const char* to_string(SegmentMode mode);

struct SegmentRequest {
  algo::GraphSegmentationOptions graph = algo::GraphSegmentationOptions::scan();
  algo::MrfGroupingOptions mrf = algo::MrfGroupingOptions::scan();
  bool group_regions = true;  // false: one region per supervertex
  // SEG-40: the old regions' labels are carried onto the new regions by vertex majority;
  // false drops them (what `segment --discard-labels` asks for).
  bool keep_labels = true;

  static SegmentRequest of(SegmentMode mode);

  std::string validate() const;
  // "mode=scannet k=0.01 min_size=20 smoothing=0.5 gamma=1.000000 color_sigma=0.1 contrast_sigma=0.05":
  // what the change records (options beyond the paper's only when they differ from it).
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
