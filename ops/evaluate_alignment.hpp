#pragma once
// `scenemark eval align` (spec/frames2d.md FR2D-60 … FR2D-64): the no-truth measure of contour
// alignment on a document's photos. Per frame the aligned masks — the document's own where the
// frame has one, else aligned afresh — are compared with the projection on the photo's edge map
// (algorithms/alignment_measure): interior kept, objects lost, chords, and the occlusion-contour
// and all-boundary edge distances before and after.

#include <vector>

#include "algorithms/alignment_measure.hpp"
#include "ops/project_masks.hpp"

namespace sm::ops {

struct AlignEvalRequest {
  ProjectRequest projection;  // frames, depth test, filter, and the alignment used where a frame has no mask
  algo::AlignmentMeasureOptions measure;
  bool fresh = false;         // align afresh even where the document has a mask
  std::string validate() const;
};

struct AlignEvalFrame {
  std::size_t position = 0;
  bool document_mask = false;  // the document's mask was measured (else one aligned afresh)
  algo::AlignmentFigures figures;
};

Result<std::vector<AlignEvalFrame>> evaluate_alignment(const model::Document& doc, const AlignEvalRequest& request,
                                                       const FrameImageSource& images, const FrameProgress& progress = {});

}  // namespace sm::ops
