#include "ops/segment.hpp"

#include <chrono>
#include <cstdio>

namespace sm::ops {

namespace {
std::size_t count_labelled(const model::Document& doc) {
  std::size_t n = 0;
  for (const auto& [id, entry] : doc.regions()) n += entry.annotation.label != model::LabelId::none;
  return n;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

std::optional<SegmentMode> segment_mode(std::string_view name) {
  if (name == "scan") return SegmentMode::scan;
  if (name == "paper") return SegmentMode::paper;
  if (name == "scannet") return SegmentMode::scannet;
  return std::nullopt;
}

const char* to_string(SegmentMode mode) {
  switch (mode) {
    case SegmentMode::scan: return "scan";
    case SegmentMode::paper: return "paper";
    case SegmentMode::scannet: return "scannet";
  }
  return "scan";
}

SegmentRequest SegmentRequest::of(SegmentMode mode) {
  SegmentRequest r;
  if (mode == SegmentMode::paper) r.graph = algo::GraphSegmentationOptions::paper();
  if (mode == SegmentMode::scannet) r.graph = algo::GraphSegmentationOptions::scannet();
  if (mode != SegmentMode::scan) r.mrf = algo::MrfGroupingOptions{};
  return r;
}

std::string SegmentRequest::validate() const {
  if (auto problem = graph.validate(); !problem.empty()) return problem;
  if (group_regions)
    if (auto problem = mrf.validate(); !problem.empty()) return problem;
  return {};
}

std::string SegmentRequest::describe() const {
  char buf[320];
  std::snprintf(buf, sizeof buf, "mode=%s k=%g min_size=%u smoothing=%g gamma=%s",
                graph.mode == algo::GraphSegmentationMode::paper ? "paper" : "scannet", graph.k, graph.min_size,
                graph.smoothing, group_regions ? std::to_string(mrf.gamma).c_str() : "none");
  std::string out = buf;
  // Options beyond the paper's are recorded only when set, so that records of the defaults
  // before them read the same.
  if (graph.mode == algo::GraphSegmentationMode::paper && graph.color_weight > 0) {
    std::snprintf(buf, sizeof buf, " color_weight=%g", graph.color_weight);
    out += buf;
  }
  if (graph.mode == algo::GraphSegmentationMode::paper && graph.convex_squaring) out += " convex_squaring=1";
  if (graph.mode == algo::GraphSegmentationMode::paper && graph.reference_edge_length > 0) {
    std::snprintf(buf, sizeof buf, " reference_edge=%g", graph.reference_edge_length);
    out += buf;
  }
  const algo::MrfGroupingOptions paper_mrf;
  if (group_regions && mrf.color_sigma != paper_mrf.color_sigma) {
    std::snprintf(buf, sizeof buf, " color_sigma=%g", mrf.color_sigma);
    out += buf;
  }
  if (group_regions && mrf.contrast_sigma > 0) {
    std::snprintf(buf, sizeof buf, " contrast_sigma=%g", mrf.contrast_sigma);
    out += buf;
  }
  return out;
}

MrfColors::MrfColors(const model::Mesh& mesh) : mesh_(mesh) {
  if (!mesh.has_colors()) grey_.setConstant(Eigen::Index(mesh.vertex_count()), 3, 128);
}

Eigen::Map<const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>> MrfColors::view() const {
  return {mesh_.has_colors() ? mesh_.colors()[0].data() : grey_.data(), Eigen::Index(mesh_.vertex_count()), 3};
}

Result<SegmentReport> segment(ChangeBuilder& b, const SegmentRequest& request) {
  if (auto problem = request.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  const model::Mesh& mesh = b.document().mesh();
  if (mesh.vertex_count() == 0) return Error(ErrorCode::invalid_argument, "the mesh has no vertices to segment");
  SegmentReport report;
  auto start = std::chrono::steady_clock::now();
  const MrfColors colors(mesh);
  const auto graph = mesh.has_colors() ? algo::graph_segmentation(mesh.position_matrix(), mesh.face_matrix(), colors.view(), request.graph)
                                       : algo::graph_segmentation(mesh.position_matrix(), mesh.face_matrix(), request.graph);
  report.graph_seconds = seconds_since(start);
  report.supervertices = graph.supervertex_count;

  std::vector<std::uint32_t> region_of(graph.supervertex_count);
  std::uint32_t regions = graph.supervertex_count;
  if (request.group_regions) {
    start = std::chrono::steady_clock::now();
    const auto grouping = algo::mrf_grouping(mesh.face_matrix(), graph.normals, colors.view(), graph.supervertex,
                                             graph.supervertex_count, request.mrf);
    if (!grouping.error.empty()) return Error(ErrorCode::invalid_argument, grouping.error);
    report.mrf_seconds = seconds_since(start);
    region_of = grouping.region;
    regions = grouping.region_count;
  } else {
    for (std::uint32_t s = 0; s < graph.supervertex_count; ++s) region_of[s] = s;
  }
  report.regions = regions;

  model::HugeVector<model::SupervertexIndex> sv(graph.supervertex.begin(), graph.supervertex.end());
  auto segmentation = model::Segmentation::create(std::move(sv));
  if (!segmentation) return segmentation.error().within("graph segmentation");
  std::vector<model::RegionAnnotation> annotations(regions);
  if (request.keep_labels)
    report.labels = carry_labels(b.document(), (*segmentation)->supervertex_of_vertex(), region_of, annotations);
  else
    report.labels.labelled_before = count_labelled(b.document());
  SM_TRY(b.replace_segmentation(*segmentation, region_of, annotations));
  SM_TRY(b.set_metadata("segmentation", request.describe()));
  return report;
}

}  // namespace sm::ops
