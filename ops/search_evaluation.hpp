#pragma once
// The object-search evaluation of §9.3 (Table 2): every instance of a class in turn is the
// template (the document's regions lying mostly inside it), the other instances of its class are
// the ground truth, a proposal is a true detection when its vertex-level IoU with one of them
// exceeds 0.5; precision, recall and F are averaged over templates, with and without the
// alignment error. spec/search.md SRC-40 … SRC-47.

#include <functional>
#include <string>
#include <vector>

#include "ops/object_search.hpp"

namespace sm::ops {

enum class InstanceGrouping {
  automatic,  // by note when every truth region has one (generated truth: the model name), else by label
  note,       // repeated objects are copies of one model: the truth region's note names it
  label,      // by label name
};

// Where each template comes from (SRC-43).
enum class TemplateSource {
  truth,    // the truth instance itself, as an annotator who refined and labelled it would have it
  regions,  // the document's regions lying mostly inside the instance
};

struct SearchEvaluationRequest {
  TemplateSource template_source = TemplateSource::truth;
  algo::ObjectSearchOptions options;  // use_alignment_error is set per row
  SamplingOptions sampling;
  InstanceGrouping grouping = InstanceGrouping::automatic;
  // Classes to evaluate (names of notes or labels); empty: every class with at least two
  // instances, except the room's structure (wall, floor, ceiling, and notes "room/…").
  std::vector<std::string> classes;
  double iou_threshold = 0.5;
  std::string validate() const;
};

struct SearchScores {
  double precision = 0, recall = 0, f = 0;
  // Average precision of the proposals in the order shown (cheapest C first, SRC-46): the mean,
  // over the instances to find, of the precision at the rank each is found (0 when missed).
  double average_precision = 0;
};

// What one proposal hit: the truth instance it overlaps most (any class), and the IoU with it.
struct ProposalOutcome {
  std::string hit;  // that instance's class; empty: nothing
  double iou = 0;
  double cost = 0, error = 0;  // the proposal's C and E
  double overlap = 0, color_distance = 0;  // its verification (SRC-47)
  bool detection = false;
};

struct TemplateEvaluation {
  RegionId instance = RegionId::none;  // in the truth
  std::string name;                    // its class
  std::size_t template_regions = 0, truths = 0;
  std::size_t proposals[2] = {0, 0}, detections[2] = {0, 0};  // [0]: without E, [1]: with E
  SearchScores scores[2];
  std::vector<ProposalOutcome> outcomes[2];
};

// One class's scores, averaged over its templates.
struct ClassEvaluation {
  std::string name;
  std::size_t templates = 0, instances = 0;
  SearchScores scores[2];  // [0]: without E, [1]: with E
};

struct SearchEvaluation {
  SearchScores without_alignment, with_alignment;  // averaged over templates
  std::vector<ClassEvaluation> classes;            // in name order
  std::vector<TemplateEvaluation> templates;
  // Instances that cannot be templates: fewer than three samples in them, or (templates from
  // regions) no region of the document lying mostly inside them.
  std::vector<std::string> skipped;
  std::string template_source;       // "truth" or "regions"
  double seconds_per_search = 0;     // mean wall time of one search (with E)
  std::string grouping;              // "note" or "label"
};

using EvaluationProgress = std::function<void(std::size_t done, std::size_t total)>;

// `doc` and `truth` must be over the same mesh; both segmented. Truth regions without a label are
// void (SRC-44): their vertices count in no proposal's size.
Result<SearchEvaluation> evaluate_search(const model::Document& doc, const model::Document& truth,
                                         const SearchEvaluationRequest& request,
                                         const EvaluationProgress& progress = {});

}  // namespace sm::ops
