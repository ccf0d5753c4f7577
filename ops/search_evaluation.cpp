#include "ops/search_evaluation.hpp"

#include <algorithm>
#include <map>
#include <unordered_map>

#include <tbb/parallel_for.h>

namespace sm::ops {

std::string SearchEvaluationRequest::validate() const {
  if (!(iou_threshold > 0 && iou_threshold < 1)) return "the IoU threshold must lie in (0, 1)";
  if (const std::string s = sampling.validate(); !s.empty()) return s;
  return options.validate();
}

namespace {

// The vertex overlaps between the document's regions and one truth instance.
using Overlap = std::unordered_map<RegionId, std::uint64_t>;

std::string class_of(const model::Document& truth, const model::RegionEntry& entry, bool by_note) {
  if (by_note) return entry.annotation.note;
  const model::Label* label = truth.label(entry.annotation.label);
  return label ? label->name : std::string{};
}

// The room itself is no object to search for: its walls are not copies of a template.
bool is_structure(const std::string& name) {
  return name == "wall" || name == "floor" || name == "ceiling" || name.rfind("room/", 0) == 0;
}

SearchScores scores_of(std::size_t proposals, std::size_t detections, std::size_t truths) {
  SearchScores s;
  s.precision = proposals == 0 ? 0.0 : double(detections) / double(proposals);
  s.recall = truths == 0 ? 0.0 : double(detections) / double(truths);
  s.f = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  return s;
}

}  // namespace

Result<SearchEvaluation> evaluate_search(const model::Document& doc, const model::Document& truth,
                                         const SearchEvaluationRequest& request, const EvaluationProgress& progress) {
  if (const std::string problem = request.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  if (doc.mesh().content_hash() != truth.mesh().content_hash())
    return Error(ErrorCode::invalid_argument, "the document and the ground truth are over different meshes");
  if (!truth.is_segmented()) return Error(ErrorCode::precondition, "the ground truth is not segmented");
  auto samples = sample_regions(doc, request.sampling);
  if (!samples) return samples.error();

  SearchEvaluation result;
  bool by_note = request.grouping == InstanceGrouping::note;
  if (request.grouping == InstanceGrouping::automatic) {
    by_note = true;
    for (const auto& [id, entry] : truth.regions())
      if (entry.annotation.note.empty()) by_note = false;
  }
  result.grouping = by_note ? "note" : "label";

  // Classes and their instances, in id order for a stable report.
  std::map<std::string, std::vector<RegionId>> instances;
  for (const RegionId id : truth.region_ids_sorted()) {
    const std::string name = class_of(truth, *truth.region(id), by_note);
    if (!name.empty()) instances[name].push_back(id);
  }
  for (const auto& wanted : request.classes)
    if (!instances.contains(wanted))
      return Error(ErrorCode::not_found, "no ground-truth instance of class '" + wanted + "' (grouped by " +
                                             result.grouping + ")");
  std::vector<std::pair<std::string, RegionId>> templates;
  std::unordered_map<RegionId, std::size_t> truth_slot;
  for (const auto& [name, ids] : instances) {
    const bool chosen = request.classes.empty()
                            ? ids.size() >= 2 && !is_structure(name)
                            : std::find(request.classes.begin(), request.classes.end(), name) != request.classes.end();
    if (!chosen) continue;
    for (const RegionId id : ids) {
      truth_slot.emplace(id, truth_slot.size());
      templates.emplace_back(name, id);
    }
  }

  // One pass over the vertices: each truth instance's overlap with each document region.
  std::vector<Overlap> overlap(truth_slot.size());
  for (model::VertexIndex v = 0; v < doc.mesh().vertex_count(); ++v) {
    const auto it = truth_slot.find(truth.region_of_vertex(v));
    if (it != truth_slot.end()) ++overlap[it->second][doc.region_of_vertex(v)];
  }
  const auto iou = [&](const Proposal& p, RegionId instance) {
    const Overlap& o = overlap[truth_slot.at(instance)];
    std::uint64_t inter = 0;
    for (const RegionId r : p.regions)
      if (const auto it = o.find(r); it != o.end()) inter += it->second;
    const std::uint64_t truth_size = truth.region(instance)->vertex_count;
    return double(inter) / double(p.vertices + truth_size - inter);
  };

  // Every truth instance's overlap too, to say what a false alarm hit.
  std::unordered_map<RegionId, Overlap> by_doc_region;  // doc region → truth instance → vertices
  for (model::VertexIndex v = 0; v < doc.mesh().vertex_count(); ++v)
    ++by_doc_region[doc.region_of_vertex(v)][truth.region_of_vertex(v)];
  const auto outcome_of = [&](const Proposal& p) {
    Overlap inter;
    for (const RegionId r : p.regions)
      for (const auto& [g, count] : by_doc_region[r]) inter[g] += count;
    ProposalOutcome o;
    o.cost = p.cost;
    o.error = p.error;
    for (const auto& [g, count] : inter) {
      const double value = double(count) / double(p.vertices + truth.region(g)->vertex_count - count);
      if (value > o.iou) {
        o.iou = value;
        o.hit = class_of(truth, *truth.region(g), by_note);
      }
    }
    return o;
  };

  std::vector<TemplateEvaluation> evaluations(templates.size());
  std::vector<char> usable(templates.size(), 0);
  std::vector<Error> errors(templates.size());
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(std::size_t{0}, templates.size(), [&](std::size_t t) {
    const auto& [name, instance] = templates[t];
    TemplateEvaluation& e = evaluations[t];
    e.instance = instance;
    e.name = name;
    // The template: the document's regions with more than half their vertices in the instance.
    SearchRequest search;
    for (const auto& [region, count] : overlap[truth_slot.at(instance)])
      if (2 * count > doc.region(region)->vertex_count) search.template_regions.push_back(region);
    std::sort(search.template_regions.begin(), search.template_regions.end());
    e.template_regions = search.template_regions.size();
    // A template too small for the samples to describe (a few points) cannot be searched with.
    std::size_t template_points = 0;
    for (const RegionId r : search.template_regions) template_points += samples->points_of_part[*samples->part_of(r)];
    if (template_points < 3) search.template_regions.clear();
    const std::vector<RegionId>& peers = instances.at(name);
    e.truths = peers.size() - 1;
    if (!search.template_regions.empty()) {
      for (int row = 0; row < 2; ++row) {
        search.options = request.options;
        search.options.use_alignment_error = row == 1;
        auto found = search_objects(doc, *samples, search);
        if (!found) {
          errors[t] = found.error();
          break;
        }
        std::vector<char> matched(peers.size(), 0);
        for (const Proposal& p : found->proposals) {
          std::size_t best = peers.size();
          double best_iou = request.iou_threshold;
          for (std::size_t k = 0; k < peers.size(); ++k)
            if (peers[k] != instance && !matched[k])
              if (const double value = iou(p, peers[k]); value > best_iou) {
                best_iou = value;
                best = k;
              }
          ProposalOutcome o = outcome_of(p);
          if (best < peers.size()) {
            matched[best] = 1;
            ++e.detections[row];
            o.detection = true;
          }
          e.outcomes[row].push_back(std::move(o));
        }
        e.proposals[row] = found->proposals.size();
        e.scores[row] = scores_of(e.proposals[row], e.detections[row], e.truths);
      }
      usable[t] = 1;
    }
    if (progress) progress(++done, templates.size());
  });
  for (std::size_t t = 0; t < templates.size(); ++t) {
    if (!errors[t].message.empty()) return errors[t];
    if (!usable[t]) {
      result.skipped.push_back(model::id_to_hex(model::raw(templates[t].second)) + " (" + templates[t].first + ")");
      continue;
    }
    result.templates.push_back(evaluations[t]);
  }
  const double n = static_cast<double>(result.templates.size());
  for (const auto& e : result.templates) {
    result.without_alignment.precision += e.scores[0].precision / n;
    result.without_alignment.recall += e.scores[0].recall / n;
    result.without_alignment.f += e.scores[0].f / n;
    result.with_alignment.precision += e.scores[1].precision / n;
    result.with_alignment.recall += e.scores[1].recall / n;
    result.with_alignment.f += e.scores[1].f / n;
  }
  return result;
}

}  // namespace sm::ops
