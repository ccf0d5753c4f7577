#include "ops/command_requests.hpp"

namespace sm::ops {

Result<SegmentRequest> segment_request(const SegmentFlags& flags) {
  const auto mode = segment_mode(flags.mode);
  if (!mode)
    return Error(ErrorCode::invalid_argument, "mode \"" + flags.mode + "\" is not scan, paper or scannet", "segment");
  SegmentRequest request = SegmentRequest::of(*mode);
  if (flags.k) request.graph.k = *flags.k;
  if (flags.min_size) request.graph.min_size = *flags.min_size;
  if (flags.smoothing) request.graph.smoothing = *flags.smoothing;
  if (flags.gamma) request.mrf.gamma = *flags.gamma;
  request.group_regions = !flags.no_regions;
  request.keep_labels = !flags.discard_labels;
  if (auto problem = request.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem, "segment");
  return request;
}

std::string segment_title(const SegmentFlags& flags) { return "Segment (" + flags.mode + ")"; }

Result<ProjectRequest> project_request(const ProjectFlags& flags) {
  ProjectRequest r;
  r.frames = flags.frames;
  r.depth_test = flags.depth_test;
  r.agreement_filter = flags.filter;
  r.align = flags.align;
  r.alignment = flags.alignment;
  r.alignment.local_shape = !flags.no_local_shape;
  r.alignment.continuity = !flags.no_continuity;
  r.alignment.smoothness = !flags.no_smoothness;
  r.alignment.edge_gate = !flags.no_edge_gate;
  r.alignment.keep_supported = !flags.keep_unsupported;
  r.alignment.search = flags.nearest_candidates ? algo::CandidateSearch::nearest : algo::CandidateSearch::normal;
  if (auto problem = r.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  if (auto problem = r.alignment.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  return r;
}

std::string project_title(const ProjectRequest& request) {
  return std::string(request.align ? "Project and align" : "Project") + " regions into frames";
}

}  // namespace sm::ops
