#pragma once
// The requests of the long commands as their front ends spell them: `segment --mode … --k …` and
// `project [--align] --depth-test …` in the CLI, segment(mode=…, k=…) and project(align=…) in the
// Python module. Each takes the flags the user gave, fills the rest from the mode's defaults,
// validates, and names the change the command records (spec/python.md PY-1, PY-2).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ops/project_masks.hpp"
#include "ops/segment.hpp"

namespace sm::ops {

struct SegmentFlags {
  std::string mode = "scan";  // scan | paper | scannet: the defaults (SEG-39)
  std::optional<double> k, smoothing;
  std::optional<std::uint32_t> min_size;
  std::optional<double> gamma;  // none: the mode's
  bool no_regions = false;
  bool discard_labels = false;  // SEG-40: else the labels are carried onto the new regions
};
// The error names the flag at fault, in context "segment".
Result<SegmentRequest> segment_request(const SegmentFlags& flags);
std::string segment_title(const SegmentFlags& flags);  // "Segment (scan)"

struct ProjectFlags {
  std::vector<std::size_t> frames;  // positions; empty: every frame
  bool align = false, depth_test = false, filter = false;
  bool no_local_shape = false, no_continuity = false, no_smoothness = false, no_edge_gate = false;
  algo::ContourAlignmentOptions alignment;  // κ₁, κ₂, candidates, δ, contour step as given
  bool keep_unsupported = false;    // FR2D-21 off: the paper's method
  bool nearest_candidates = false;  // the paper's k nearest edge pixels, not those along the normal
};
Result<ProjectRequest> project_request(const ProjectFlags& flags);
std::string project_title(const ProjectRequest& request);  // "Project and align regions into frames"

}  // namespace sm::ops
