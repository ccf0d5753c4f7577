#include "ops/search_evaluation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <optional>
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
using BySupervertex = std::unordered_map<model::SupervertexIndex, std::uint64_t>;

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

void add_scores(SearchScores& sum, const SearchScores& s) {
  sum.precision += s.precision;
  sum.recall += s.recall;
  sum.f += s.f;
  sum.average_precision += s.average_precision;
}

SearchScores scaled(SearchScores s, std::size_t n) {
  if (n == 0) return {};
  const double k = 1.0 / double(n);
  return {s.precision * k, s.recall * k, s.f * k, s.average_precision * k};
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

  // Void (SRC-44): a truth region without a label is nobody's object; its vertices count in no
  // proposal's size, as ScanNet's benchmark ignores unannotated vertices.
  const auto is_void = [&](RegionId g) { return truth.region(g)->annotation.label == LabelId::none; };
  // One pass over the vertices, per supervertex of the document (a proposal is regions and
  // supervertices, SRC-48): each truth instance's overlap with it, its overlap with every truth
  // region, and its void vertices.
  const model::Segmentation& segmentation = *doc.segmentation();
  std::vector<BySupervertex> overlap(truth_slot.size());
  std::vector<Overlap> by_supervertex(doc.supervertex_count());  // supervertex → truth region → vertices
  std::vector<std::uint64_t> void_vertices(doc.supervertex_count(), 0);
  for (model::VertexIndex v = 0; v < doc.mesh().vertex_count(); ++v) {
    const RegionId g = truth.region_of_vertex(v);
    const model::SupervertexIndex sv = segmentation.supervertex_of(v);
    if (const auto it = truth_slot.find(g); it != truth_slot.end()) ++overlap[it->second][sv];
    ++by_supervertex[sv][g];
    if (is_void(g)) ++void_vertices[sv];
  }
  const auto count_in = [](const BySupervertex& o, model::SupervertexIndex sv) -> std::uint64_t {
    const auto it = o.find(sv);
    return it == o.end() ? 0 : it->second;
  };
  const auto members = [&](const Proposal& p) {
    std::vector<model::SupervertexIndex> svs(p.supervertices.begin(), p.supervertices.end());
    for (const RegionId r : p.regions) svs.insert(svs.end(), doc.region(r)->supervertices.begin(), doc.region(r)->supervertices.end());
    return svs;
  };
  // A proposal's size: its vertices that are neither void nor the template's own (a template
  // from the truth took its vertices out of their regions).
  const auto size_of = [&](std::span<const model::SupervertexIndex> svs, const BySupervertex* template_overlap) {
    std::uint64_t n = 0;
    for (const auto sv : svs) {
      n += segmentation.size_of(sv) - void_vertices[sv];
      if (template_overlap) n -= std::min<std::uint64_t>(count_in(*template_overlap, sv), segmentation.size_of(sv) - void_vertices[sv]);
    }
    return n;
  };
  const auto iou = [&](std::span<const model::SupervertexIndex> svs, std::uint64_t size, RegionId instance) {
    const BySupervertex& o = overlap[truth_slot.at(instance)];
    std::uint64_t inter = 0;
    for (const auto sv : svs) inter += count_in(o, sv);
    const std::uint64_t truth_size = truth.region(instance)->vertex_count;
    return double(inter) / double(size + truth_size - inter);
  };
  // What a proposal hit: the non-void truth region it overlaps most, the template excluded.
  const auto outcome_of = [&](const Proposal& p, std::span<const model::SupervertexIndex> svs, std::uint64_t size,
                              RegionId template_instance) {
    Overlap inter;
    for (const auto sv : svs)
      for (const auto& [g, count] : by_supervertex[sv])
        if (!is_void(g) && g != template_instance) inter[g] += count;
    ProposalOutcome o;
    o.cost = p.cost;
    o.error = p.error;
    o.overlap = p.overlap;
    o.color_distance = p.color_distance;
    for (const auto& [g, count] : inter) {
      const double value = double(count) / double(size + truth.region(g)->vertex_count - count);
      if (value > o.iou) {
        o.iou = value;
        o.hit = class_of(truth, *truth.region(g), by_note);
      }
    }
    return o;
  };
  const bool from_truth = request.template_source == TemplateSource::truth;
  result.template_source = from_truth ? "truth" : "regions";

  std::vector<TemplateEvaluation> evaluations(templates.size());
  std::vector<char> usable(templates.size(), 0);
  std::vector<Error> errors(templates.size());
  std::vector<double> seconds(templates.size(), 0);
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(std::size_t{0}, templates.size(), [&](std::size_t t) {
    // Named, not a structured binding: Clang 14 (the fuzz build's) cannot capture one in a lambda.
    const std::string& name = templates[t].first;
    const RegionId instance = templates[t].second;
    TemplateEvaluation& e = evaluations[t];
    e.instance = instance;
    e.name = name;
    const BySupervertex& own = overlap[truth_slot.at(instance)];
    Overlap own_regions;  // the instance's vertices per document region
    for (const auto& [sv, count] : own) own_regions[doc.region_of(sv)] += count;
    // The template: the instance's own samples (from the truth), or the document's regions with
    // more than half their vertices in the instance (from regions).
    SearchRequest search;
    for (const auto& [region, count] : own_regions)
      if (from_truth || 2 * count > doc.region(region)->vertex_count) search.template_regions.push_back(region);
    const auto in_instance = [&](const RegionSamples& s) {
      std::vector<std::uint32_t> points;
      for (std::uint32_t i = 0; i < s.samples.vertex.size(); ++i)
        if (truth.region_of_vertex(s.samples.vertex[i]) == instance) points.push_back(i);
      return points;
    };
    const auto template_samples_of = [&](const RegionSamples& s) {
      return from_truth ? in_instance(s).size() : samples_in(s, search.template_regions);
    };
    // Sampled densely enough for this template (SRC-50); the shared sampling when it is.
    std::optional<RegionSamples> denser;
    if (request.sampling.template_points > 0) {
      const std::size_t have = template_samples_of(*samples);
      if (have > 0 && have < request.sampling.template_points) {
        auto resampled = sample_for_template(doc, request.sampling, template_samples_of);
        if (!resampled) {
          errors[t] = resampled.error();
          return;
        }
        denser = std::move(*resampled);
      }
    }
    const RegionSamples& scene = denser ? *denser : *samples;
    std::vector<std::uint32_t> template_samples;
    if (from_truth) template_samples = in_instance(scene);
    const std::size_t template_points = from_truth ? template_samples.size() : samples_in(scene, search.template_regions);
    std::sort(search.template_regions.begin(), search.template_regions.end());
    e.template_regions = search.template_regions.size();
    const std::vector<RegionId>& peers = instances.at(name);
    e.truths = peers.size() - 1;
    // A template too small for the samples to describe (a few points) cannot be searched with.
    if (template_points >= 3) {
      for (int row = 0; row < 2; ++row) {
        search.options = request.options;
        search.options.use_alignment_error = row == 1;
        const auto start = std::chrono::steady_clock::now();
        auto found = from_truth ? search_with_samples(doc, scene, template_samples, search.options)
                                : search_objects(doc, scene, search);
        if (row == 1) seconds[t] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!found) {
          errors[t] = found.error();
          break;
        }
        std::vector<char> matched(peers.size(), 0);
        double precision_sum = 0;  // of the ranks where an instance is found
        for (const Proposal& p : found->proposals) {
          const std::vector<model::SupervertexIndex> svs = members(p);
          const std::uint64_t size = size_of(svs, from_truth ? &own : nullptr);
          std::size_t best = peers.size();
          double best_iou = request.iou_threshold;
          for (std::size_t k = 0; k < peers.size(); ++k)
            if (peers[k] != instance && !matched[k])
              if (const double value = iou(svs, size, peers[k]); value > best_iou) {
                best_iou = value;
                best = k;
              }
          ProposalOutcome o = outcome_of(p, svs, size, instance);
          if (best < peers.size()) {
            matched[best] = 1;
            ++e.detections[row];
            o.detection = true;
            precision_sum += double(e.detections[row]) / double(e.outcomes[row].size() + 1);
          }
          e.outcomes[row].push_back(std::move(o));
        }
        e.proposals[row] = found->proposals.size();
        e.scores[row] = scores_of(e.proposals[row], e.detections[row], e.truths);
        e.scores[row].average_precision = e.truths == 0 ? 0.0 : precision_sum / double(e.truths);
      }
      usable[t] = 1;
    }
    if (progress) progress(++done, templates.size());
  });
  double seconds_sum = 0;
  std::map<std::string, ClassEvaluation> classes;
  for (std::size_t t = 0; t < templates.size(); ++t) {
    if (!errors[t].message.empty()) return errors[t];
    ClassEvaluation& c = classes[templates[t].first];
    c.name = templates[t].first;
    ++c.instances;
    if (!usable[t]) {
      result.skipped.push_back(model::id_to_hex(model::raw(templates[t].second)) + " (" + templates[t].first + ")");
      continue;
    }
    ++c.templates;
    for (int row = 0; row < 2; ++row) add_scores(c.scores[row], evaluations[t].scores[row]);
    seconds_sum += seconds[t];
    result.templates.push_back(evaluations[t]);
  }
  for (auto& [name, c] : classes) {
    for (int row = 0; row < 2; ++row) c.scores[row] = scaled(c.scores[row], c.templates);
    result.classes.push_back(c);
  }
  for (const auto& e : result.templates) {
    add_scores(result.without_alignment, e.scores[0]);
    add_scores(result.with_alignment, e.scores[1]);
  }
  result.without_alignment = scaled(result.without_alignment, result.templates.size());
  result.with_alignment = scaled(result.with_alignment, result.templates.size());
  result.seconds_per_search = result.templates.empty() ? 0.0 : seconds_sum / double(result.templates.size());
  return result;
}

}  // namespace sm::ops
