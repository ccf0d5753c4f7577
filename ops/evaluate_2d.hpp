#pragma once
// 2D OCE of the paper's Table 3 (§9.4, spec/frames2d.md FR2D-30): per method — projection,
// local shape, + continuity, + smoothness, all — the masks of the frames computed afresh and
// compared with ground-truth instance masks; the document's own masks as one more row.

#include <functional>
#include <string>
#include <vector>

#include "ops/project_masks.hpp"

namespace sm::ops {

// Ground truth of frame `position`: one object id per pixel (≥ 0), −1 = void; `width` × `height`
// is the frame's camera, which the truth image must match.
using TruthSource = std::function<Result<std::vector<std::int32_t>>(std::size_t position, int width, int height)>;

struct Oce2dRow {
  std::string method;  // "projection", "local shape", "local shape + continuity", …, "document"
  double oce = 0;      // mean over the frames of the per-frame OCE
  double mean_iou = 0; // mean over frames of the mean IoU of each truth object with its best segment
  std::size_t frames = 0;
};

struct Oce2dRequest {
  ProjectRequest projection;  // frames, depth test, filter; `align` and the terms are ignored
  algo::ContourAlignmentOptions alignment;  // κ₁, κ₂, k, δ, …; the rows switch the terms
  // Truth pixels within this many pixels (Chebyshev) of a truth boundary are left out of OCE and
  // IoU (FR2D-32, the 2D form of SEG-34); 0 = Polak's OCE exactly.
  unsigned boundary_tolerance = 0;
};

// The methods of Table 3 as alignment options (nullopt: projection alone).
struct Oce2dMethod {
  std::string name;
  std::optional<algo::ContourAlignmentOptions> alignment;
};
std::vector<Oce2dMethod> table3_methods(const algo::ContourAlignmentOptions& base);

Result<std::vector<Oce2dRow>> evaluate_oce_2d(const model::Document& doc, const Oce2dRequest& request,
                                              const FrameImageSource& images, const TruthSource& truth,
                                              const FrameProgress& progress = {});

// Mean over the truth objects of the best IoU any segment reaches with it (−1 on either side
// is ignored): the projection check of FR2D-2.
double mean_best_iou(std::span<const std::int32_t> truth, std::span<const std::int32_t> segmentation);

}  // namespace sm::ops
