#include "ops/object_search.hpp"

#include <algorithm>
#include <set>

#include "algorithms/vertex_normals.hpp"
#include "ops/refine.hpp"

namespace sm::ops {

std::string SamplingOptions::validate() const {
  if (count < 100 || count > 1'000'000) return "the sample count must be in 100 … 1,000,000";
  return {};
}

algo::SearchScene RegionSamples::scene() const {
  return {samples.points, samples.normals, part_of_point, static_cast<std::uint32_t>(regions.size())};
}

std::optional<std::uint32_t> RegionSamples::part_of(RegionId region) const {
  const auto it = std::lower_bound(regions.begin(), regions.end(), region);
  if (it == regions.end() || *it != region) return std::nullopt;
  return static_cast<std::uint32_t>(it - regions.begin());
}

Result<RegionSamples> sample_regions(const model::Document& doc, const SamplingOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  if (!doc.is_segmented())
    return Error(ErrorCode::precondition, "the document is not segmented: run `scenemark segment` first");
  const model::Mesh& mesh = doc.mesh();
  RegionSamples result;
  // The normals the segmentation sees (§4.1): the mesh's own, else area-weighted and bilateral
  // filtered ones, which a noisy scan needs for stable local frames.
  algo::NormalsMatrix computed;
  std::span<const Eigen::Vector3f> normals = mesh.normals();
  if (!mesh.has_normals()) {
    computed = algo::vertex_normals(mesh.position_matrix(), mesh.face_matrix(), algo::VertexNormalsOptions{}).normals;
    normals = {reinterpret_cast<const Eigen::Vector3f*>(computed.data()), static_cast<std::size_t>(computed.rows())};
  }
  result.samples = algo::sample_surface(mesh.position_matrix(), mesh.face_matrix(), normals, options.count, options.seed);
  result.regions = doc.region_ids_sorted();
  result.points_of_part.assign(result.regions.size(), 0);
  result.part_of_point.resize(result.samples.points.size());
  for (std::size_t i = 0; i < result.samples.points.size(); ++i) {
    const std::uint32_t part = *result.part_of(doc.region_of_vertex(result.samples.vertex[i]));
    result.part_of_point[i] = part;
    ++result.points_of_part[part];
  }
  return result;
}

std::string SearchRequest::validate() const {
  if (template_regions.empty()) return "the template is empty: name at least one region";
  return options.validate();
}

namespace {

Result<std::vector<std::uint32_t>> template_parts(const model::Document& doc, const RegionSamples& samples,
                                                  const SearchRequest& request) {
  if (const std::string problem = request.validate(); !problem.empty())
    return Error(ErrorCode::invalid_argument, problem);
  std::vector<std::uint32_t> parts;
  std::size_t points = 0;
  for (const RegionId r : request.template_regions) {
    const auto part = samples.part_of(r);
    if (!doc.has_region(r) || !part)
      return Error(ErrorCode::not_found, "template region " + model::id_to_hex(model::raw(r)) + " does not exist");
    parts.push_back(*part);
    points += samples.points_of_part[*part];
  }
  if (points < 3)
    return Error(ErrorCode::invalid_argument,
                 "the template has " + std::to_string(points) +
                     " surface samples, too few to describe its shape (at least 3; sample more densely)");
  return parts;
}

Proposal proposal_of(const model::Document& doc, const RegionSamples& samples, const algo::FoundObject& object) {
  Proposal p;
  for (const std::uint32_t part : object.parts) {
    p.regions.push_back(samples.regions[part]);
    p.vertices += doc.region(samples.regions[part])->vertex_count;
  }
  p.cost = object.cost;
  p.error = object.error;
  p.bounds = object.bounds;
  return p;
}

}  // namespace

Result<SearchReport> search_objects(const model::Document& doc, const RegionSamples& samples,
                                    const SearchRequest& request, const algo::SearchControl& control) {
  auto parts = template_parts(doc, samples, request);
  if (!parts) return parts.error();
  // SRC-26: below the default τs the threshold filters what the default search finds, so a
  // lower τs only ever removes proposals (the sequential search itself is not monotone in τs:
  // a window's object found under one threshold takes regions out of later windows).
  algo::ObjectSearchOptions search_options = request.options;
  search_options.shape_threshold = std::max(request.options.shape_threshold, algo::ObjectSearchOptions{}.shape_threshold);
  const algo::SearchOutcome outcome = algo::search_objects(samples.scene(), *parts, search_options, control);
  SearchReport report;
  for (const std::uint32_t part : *parts) report.template_points += samples.points_of_part[part];
  report.windows = outcome.windows;
  report.windows_examined = outcome.windows_examined;
  report.evaluations = outcome.evaluations;
  report.cancelled = outcome.cancelled;
  for (const auto& object : outcome.objects)
    if (object.cost < request.options.shape_threshold) report.proposals.push_back(proposal_of(doc, samples, object));
  // SRC-27: best first — by C, ties in the order found.
  std::stable_sort(report.proposals.begin(), report.proposals.end(),
                   [](const Proposal& a, const Proposal& b) { return a.cost < b.cost; });
  return report;
}

Result<GuidedReport> guided_merge(const model::Document& doc, const RegionSamples& samples,
                                  const SearchRequest& request, RegionId seed) {
  auto parts = template_parts(doc, samples, request);
  if (!parts) return parts.error();
  const auto seed_part = samples.part_of(seed);
  if (!doc.has_region(seed) || !seed_part)
    return Error(ErrorCode::not_found, "seed region " + model::id_to_hex(model::raw(seed)) + " does not exist");
  if (std::find(parts->begin(), parts->end(), *seed_part) != parts->end())
    return Error(ErrorCode::invalid_argument,
                 "seed region " + model::id_to_hex(model::raw(seed)) + " is part of the template: pick a region of another object");
  if (samples.points_of_part[*seed_part] == 0)
    return Error(ErrorCode::invalid_argument, "seed region " + model::id_to_hex(model::raw(seed)) +
                                                  " has no surface samples (too small to search from)");
  const algo::GuidedOutcome outcome = algo::grow_from_seed(samples.scene(), *parts, *seed_part, request.options);
  return GuidedReport{proposal_of(doc, samples, outcome.object), outcome.matched, outcome.evaluations};
}

LabelId template_label(const model::Document& doc, std::span<const RegionId> template_regions) {
  for (const RegionId r : template_regions)
    if (const auto* entry = doc.region(r); entry && entry->annotation.label != LabelId::none) return entry->annotation.label;
  return LabelId::none;
}

Result<std::vector<RegionId>> accept_proposals(ChangeBuilder& b, std::span<const Proposal> proposals, LabelId label) {
  std::set<RegionId> seen;
  for (std::size_t i = 0; i < proposals.size(); ++i)
    for (const RegionId r : proposals[i].regions)
      if (!seen.insert(r).second)
        return Error(ErrorCode::invalid_argument, "region " + model::id_to_hex(model::raw(r)) + " is in two proposals",
                     "proposal " + std::to_string(i + 1));
  std::vector<RegionId> objects;
  for (std::size_t i = 0; i < proposals.size(); ++i) {
    const Proposal& p = proposals[i];
    if (p.regions.empty()) return Error(ErrorCode::invalid_argument, "an empty proposal", "proposal " + std::to_string(i + 1));
    RegionId object = p.regions.front();
    if (p.regions.size() > 1) {
      auto merged = merge_regions(b, p.regions);
      if (!merged) return merged.error().within("proposal " + std::to_string(i + 1));
      object = *merged;
    }
    if (label != LabelId::none && b.document().region(object)->annotation.label != label) {
      if (Status s = label_region(b, object, label); !s) return s.error().within("proposal " + std::to_string(i + 1));
    }
    objects.push_back(object);
  }
  return objects;
}

}  // namespace sm::ops
