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

struct SearchEvaluationRequest {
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
};

// What one proposal hit: the truth instance it overlaps most (any class), and the IoU with it.
struct ProposalOutcome {
  std::string hit;  // that instance's class; empty: nothing
  double iou = 0;
  double cost = 0, error = 0;  // the proposal's C and E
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

struct SearchEvaluation {
  SearchScores without_alignment, with_alignment;  // averaged over templates
  std::vector<TemplateEvaluation> templates;
  // Instances no region of the document lies mostly inside, or whose regions hold fewer than
  // three samples: they cannot be templates.
  std::vector<std::string> skipped;
  std::string grouping;              // "note" or "label"
};

using EvaluationProgress = std::function<void(std::size_t done, std::size_t total)>;

// `doc` and `truth` must be over the same mesh; both segmented.
Result<SearchEvaluation> evaluate_search(const model::Document& doc, const model::Document& truth,
                                         const SearchEvaluationRequest& request,
                                         const EvaluationProgress& progress = {});

}  // namespace sm::ops
