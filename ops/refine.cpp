#include "ops/refine.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/mrf_grouping.hpp"
#include "ops/segment.hpp"

namespace sm::ops {

namespace {
std::string hex(RegionId id) { return model::id_to_hex(raw(id)); }
}  // namespace

Result<RegionId> merge_regions(ChangeBuilder& b, std::span<const RegionId> regions) {
  const model::Document& doc = b.document();
  std::vector<RegionId> distinct;
  for (const RegionId r : regions) {
    if (!doc.has_region(r)) return Error(ErrorCode::not_found, "unknown region " + hex(r));
    if (std::find(distinct.begin(), distinct.end(), r) == distinct.end()) distinct.push_back(r);
  }
  if (distinct.size() < 2)
    return Error(ErrorCode::invalid_argument, "merge needs at least two different regions (the stroke touches " +
                                                  std::to_string(distinct.size()) + ")");
  const RegionId target = distinct[0];
  std::optional<model::RegionAnnotation> annotation;
  if (doc.region(target)->annotation.label == LabelId::none)
    for (const RegionId r : distinct)
      if (doc.region(r)->annotation.label != LabelId::none) {
        annotation = doc.region(r)->annotation;
        break;
      }
  SM_TRY(b.merge_regions(target, std::span(distinct).subspan(1)));
  if (annotation) {
    SM_TRY(b.set_region_label(target, annotation->label));
    SM_TRY(b.set_region_note(target, annotation->note));
  }
  return target;
}

Result<RegionId> extract_supervertices(ChangeBuilder& b, std::span<const model::SupervertexIndex> supervertices) {
  const model::Document& doc = b.document();
  if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document is not segmented (run segment first)");
  if (supervertices.empty()) return Error(ErrorCode::invalid_argument, "no supervertices to extract");
  std::vector<model::SupervertexIndex> unique(supervertices.begin(), supervertices.end());
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  for (const auto s : unique)
    if (s >= doc.supervertex_count())
      return Error(ErrorCode::out_of_range, "supervertex " + std::to_string(s) + " is out of range (the document has " +
                                                std::to_string(doc.supervertex_count()) + ")");
  const RegionId source = doc.region_of(unique[0]);
  for (const auto s : unique)
    if (doc.region_of(s) != source)
      return Error(ErrorCode::invalid_argument, "the supervertices to extract lie in more than one region (" + hex(source) +
                                                    " and " + hex(doc.region_of(s)) + "); extract from one region at a time");
  if (unique.size() == doc.region(source)->supervertices.size())
    return Error(ErrorCode::invalid_argument,
                 "extracting every supervertex of region " + hex(source) + " would leave it empty; nothing to extract");
  return b.extract(unique);
}

std::string SplitRequest::validate() const {
  if (!(gamma >= 0.0) || !std::isfinite(gamma)) return "split gamma must be finite and >= 0";
  if (first == last) return "the stroke's ends lie on one supervertex; draw it across the boundary to split along";
  return {};
}

Result<SplitReport> split_region(ChangeBuilder& b, const SplitRequest& request) {
  const model::Document& doc = b.document();
  if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document is not segmented (run segment first)");
  const std::size_t count = doc.supervertex_count();
  for (const auto s : {request.first, request.last})
    if (s >= count)
      return Error(ErrorCode::out_of_range,
                   "supervertex " + std::to_string(s) + " is out of range (the document has " + std::to_string(count) + ")");
  if (auto problem = request.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  const RegionId region = doc.region_of(request.first);
  if (doc.region_of(request.last) != region)
    return Error(ErrorCode::invalid_argument, "the stroke ends in region " + hex(doc.region_of(request.last)) +
                                                  ", not in region " + hex(region) + " where it starts");
  std::vector<std::uint32_t> subset(doc.region(region)->supervertices.begin(), doc.region(region)->supervertices.end());
  std::sort(subset.begin(), subset.end());  // the result must not depend on the index's order

  const model::Mesh& mesh = doc.mesh();
  const MrfColors colors(mesh);
  const auto sv = doc.segmentation()->supervertex_of_vertex();
  const auto [features, graph] = algo::subset_supervertex_problem(mesh.position_matrix(), mesh.face_matrix(), colors.view(), sv,
                                                                  static_cast<std::uint32_t>(count), subset);
  algo::MrfGroupingOptions options;
  options.gamma = request.gamma;
  options.subset = subset;
  options.must_separate = std::array<std::uint32_t, 2>{request.first, request.last};
  options.max_classes = 2;  // REF-12: two sides of the stroke's cut (SEG-28)
  const auto grouping = algo::mrf_grouping(features, graph, options);
  if (!grouping.error.empty()) return Error(ErrorCode::invalid_argument, grouping.error);

  // Part of `first` stays; every other part becomes a region of its own.
  std::uint32_t kept = 0;
  for (std::size_t k = 0; k < subset.size(); ++k)
    if (subset[k] == request.first) kept = grouping.region[k];
  std::vector<std::vector<model::SupervertexIndex>> parts(grouping.region_count);
  for (std::size_t k = 0; k < subset.size(); ++k) parts[grouping.region[k]].push_back(subset[k]);
  SplitReport report;
  report.region = region;
  report.supervertices = subset.size();
  for (std::uint32_t p = 0; p < grouping.region_count; ++p) {
    if (p == kept) continue;
    auto id = b.extract(parts[p]);
    if (!id) return id.error();
    report.created.push_back(*id);
  }
  return report;
}

Status label_region(ChangeBuilder& b, RegionId region, LabelId label, std::optional<std::string> note) {
  const model::Document& doc = b.document();
  if (!doc.has_region(region)) return Error(ErrorCode::not_found, "unknown region " + hex(region));
  if (label != LabelId::none && !doc.label(label))
    return Error(ErrorCode::not_found, "unknown label " + model::id_to_hex(raw(label)));
  SM_TRY(b.set_region_label(region, label));
  if (note) SM_TRY(b.set_region_note(region, std::move(*note)));
  return {};
}

}  // namespace sm::ops
