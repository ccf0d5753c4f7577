#include "ops/object_search.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "algorithms/vertex_normals.hpp"
#include "ops/refine.hpp"

namespace sm::ops {

std::string SamplingOptions::validate() const {
  if (count < 100 || count > 1'000'000) return "the sample count must be in 100 … 1,000,000";
  if (template_points > 100'000) return "the template's sample count must be at most 100,000";
  return {};
}

algo::SearchScene RegionSamples::scene() const {
  return {samples.points,
          samples.normals,
          colors,
          part_of_point,
          static_cast<std::uint32_t>(regions.size()),
          supervertex_of_point,
          static_cast<std::uint32_t>(supervertex_count)};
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
  if (mesh.has_colors()) {
    result.colors.reserve(result.samples.vertex.size());
    for (const std::uint32_t v : result.samples.vertex) {
      const model::Rgb8 c = mesh.colors()[v];
      result.colors.emplace_back(c[0], c[1], c[2]);
    }
  }
  result.regions = doc.region_ids_sorted();
  result.points_of_part.assign(result.regions.size(), 0);
  result.part_of_point.resize(result.samples.points.size());
  result.supervertex_of_point.resize(result.samples.points.size());
  result.supervertex_count = doc.supervertex_count();
  for (std::size_t i = 0; i < result.samples.points.size(); ++i) {
    result.supervertex_of_point[i] = doc.segmentation()->supervertex_of(result.samples.vertex[i]);
    const std::uint32_t part = *result.part_of(doc.region_of_vertex(result.samples.vertex[i]));
    result.part_of_point[i] = part;
    ++result.points_of_part[part];
  }
  return result;
}

Result<RegionSamples> sample_for_template(const model::Document& doc, const SamplingOptions& options,
                                          const std::function<std::size_t(const RegionSamples&)>& template_samples) {
  auto samples = sample_regions(doc, options);
  if (!samples || options.template_points == 0) return samples;
  const std::size_t have = template_samples(*samples);
  if (have >= options.template_points || have == 0) return samples;
  SamplingOptions denser = options;
  const double scale = double(options.template_points) / double(have);
  denser.count = std::min<std::size_t>(1'000'000, static_cast<std::size_t>(std::ceil(double(options.count) * scale)));
  if (denser.count <= options.count) return samples;
  return sample_regions(doc, denser);
}

std::size_t samples_in(const RegionSamples& samples, std::span<const RegionId> regions) {
  std::size_t n = 0;
  for (const RegionId r : regions)
    if (const auto part = samples.part_of(r)) n += samples.points_of_part[*part];
  return n;
}

std::string SearchRequest::validate() const {
  if (template_regions.empty()) return "the template is empty: name at least one region";
  return options.validate();
}

namespace {

Error too_few_samples(std::size_t points) {
  return Error(ErrorCode::invalid_argument,
               "the template has " + std::to_string(points) +
                   " surface samples, too few to describe its shape (at least 3; sample more densely)");
}

Result<algo::SearchTemplate> template_parts(const model::Document& doc, const RegionSamples& samples,
                                                  const SearchRequest& request) {
  if (const std::string problem = request.validate(); !problem.empty())
    return Error(ErrorCode::invalid_argument, problem);
  std::vector<std::uint32_t> parts;
  for (const RegionId r : request.template_regions) {
    const auto part = samples.part_of(r);
    if (!doc.has_region(r) || !part)
      return Error(ErrorCode::not_found, "template region " + model::id_to_hex(model::raw(r)) + " does not exist");
    parts.push_back(*part);
  }
  algo::SearchTemplate t = algo::template_of_parts(samples.scene(), parts);
  if (t.points.size() < 3) return too_few_samples(t.points.size());
  return t;
}

Proposal proposal_of(const model::Document& doc, const RegionSamples& samples, const algo::FoundObject& object) {
  Proposal p;
  for (const std::uint32_t part : object.parts) {
    p.regions.push_back(samples.regions[part]);
    p.vertices += doc.region(samples.regions[part])->vertex_count;
  }
  for (const std::uint32_t sv : object.pieces) {
    p.supervertices.push_back(sv);
    p.vertices += doc.segmentation()->size_of(sv);
  }
  p.cost = object.cost;
  p.error = object.error;
  p.overlap = object.overlap;
  p.color_distance = object.color_distance;
  p.score = object.score;
  p.bounds = object.bounds;
  return p;
}

// SRC-26: below the default τs the threshold filters what the default search finds, so a lower
// τs only ever removes proposals (the search itself is not monotone in τs: an object found under
// one threshold takes regions out of the other candidates).
algo::ObjectSearchOptions widened(algo::ObjectSearchOptions options) {
  options.shape_threshold = std::max(options.shape_threshold, algo::ObjectSearchOptions{}.shape_threshold);
  return options;
}

// `search_threshold` is the τs asked for; proposals at or above it are dropped here.
SearchReport report_of(const model::Document& doc, const RegionSamples& samples, const algo::SearchTemplate& t,
                       const algo::SearchOutcome& outcome, double search_threshold) {
  SearchReport report;
  report.template_points = t.points.size();
  report.windows = outcome.windows;
  report.windows_examined = outcome.windows_examined;
  report.evaluations = outcome.evaluations;
  report.cancelled = outcome.cancelled;
  // The search lists its objects lowest score first (SRC-46); SRC-27 keeps that order.
  for (const auto& object : outcome.objects)
    if (object.cost < search_threshold) report.proposals.push_back(proposal_of(doc, samples, object));
  return report;
}

}  // namespace

Result<SearchReport> search_objects(const model::Document& doc, const RegionSamples& samples,
                                    const SearchRequest& request, const algo::SearchControl& control) {
  auto parts = template_parts(doc, samples, request);
  if (!parts) return parts.error();
  return report_of(doc, samples, *parts, algo::search_objects(samples.scene(), *parts, widened(request.options), control),
                   request.options.shape_threshold);
}

Result<SearchReport> search_with_samples(const model::Document& doc, const RegionSamples& samples,
                                         std::span<const std::uint32_t> template_samples,
                                         const algo::ObjectSearchOptions& options, const algo::SearchControl& control) {
  if (const std::string problem = options.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  algo::SearchTemplate t;
  t.points.assign(template_samples.begin(), template_samples.end());
  if (t.points.size() < 3) return too_few_samples(t.points.size());
  // The template's samples belong to no part: the annotator has taken them out of their regions.
  std::vector<std::uint32_t> part_of_point = samples.part_of_point;
  for (const std::uint32_t p : t.points) {
    if (p >= part_of_point.size()) return Error(ErrorCode::invalid_argument, "a template sample out of range");
    part_of_point[p] = algo::kNoPart;
  }
  algo::SearchScene scene = samples.scene();
  scene.part_of_point = part_of_point;
  return report_of(doc, samples, t, algo::search_objects(scene, t, widened(options), control), options.shape_threshold);
}

Result<GuidedReport> guided_merge(const model::Document& doc, const RegionSamples& samples,
                                  const SearchRequest& request, RegionId seed) {
  auto parts = template_parts(doc, samples, request);
  if (!parts) return parts.error();
  const auto seed_part = samples.part_of(seed);
  if (!doc.has_region(seed) || !seed_part)
    return Error(ErrorCode::not_found, "seed region " + model::id_to_hex(model::raw(seed)) + " does not exist");
  if (std::binary_search(parts->parts.begin(), parts->parts.end(), *seed_part))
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
  std::set<model::SupervertexIndex> seen_supervertices;
  for (std::size_t i = 0; i < proposals.size(); ++i) {
    for (const RegionId r : proposals[i].regions)
      if (!seen.insert(r).second)
        return Error(ErrorCode::invalid_argument, "region " + model::id_to_hex(model::raw(r)) + " is in two proposals",
                     "proposal " + std::to_string(i + 1));
    for (const model::SupervertexIndex sv : proposals[i].supervertices) {
      if (sv >= b.document().supervertex_count())
        return Error(ErrorCode::not_found, "supervertex " + std::to_string(sv) + " does not exist",
                     "proposal " + std::to_string(i + 1));
      if (!seen_supervertices.insert(sv).second || seen.contains(b.document().region_of(sv)))
        return Error(ErrorCode::invalid_argument, "supervertex " + std::to_string(sv) + " is in two proposals",
                     "proposal " + std::to_string(i + 1));
    }
  }
  std::vector<RegionId> objects;
  for (std::size_t i = 0; i < proposals.size(); ++i) {
    const Proposal& p = proposals[i];
    const std::string where = "proposal " + std::to_string(i + 1);
    if (p.regions.empty() && p.supervertices.empty()) return Error(ErrorCode::invalid_argument, "an empty proposal", where);
    // Pieces leave their regions first, one new region per region they came from (REF-11);
    // a region whose supervertices are all in the proposal is taken whole.
    std::vector<RegionId> members = p.regions;
    std::map<RegionId, std::vector<model::SupervertexIndex>> pieces;
    for (const model::SupervertexIndex sv : p.supervertices) pieces[b.document().region_of(sv)].push_back(sv);
    for (const auto& [region, svs] : pieces) {
      if (svs.size() == b.document().region(region)->supervertices.size()) {
        members.push_back(region);
        continue;
      }
      auto extracted = extract_supervertices(b, svs);
      if (!extracted) return extracted.error().within(where);
      members.push_back(*extracted);
    }
    RegionId object = members.front();
    if (members.size() > 1) {
      auto merged = merge_regions(b, members);
      if (!merged) return merged.error().within(where);
      object = *merged;
    }
    if (label != LabelId::none && b.document().region(object)->annotation.label != label) {
      if (Status s = label_region(b, object, label); !s) return s.error().within(where);
    }
    objects.push_back(object);
  }
  return objects;
}

}  // namespace sm::ops
