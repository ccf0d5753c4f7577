#pragma once
// Annotation effort (issue "Interactive refinement"): a simulated annotator that turns a
// segmented document into a ground truth over the same mesh with the refinement commands only
// (split, extract, merge, labels, label), and counts each — the measurable proxy for the
// paper's "under 30 minutes per scene". spec/refine.md REF-40 … REF-44.

#include <cstddef>

#include "algorithms/oce.hpp"
#include "model/document.hpp"
#include "ops/evaluate.hpp"

namespace sm::ops {

struct EffortReport {
  std::size_t splits = 0, split_attempts = 0;  // attempts include splits the annotator undid
  std::size_t extracts = 0, merges = 0;
  std::size_t label_creations = 0, labellings = 0;  // label_creations: commands (one `labels import`)
  std::size_t labels_created = 0;                    // labels that import created
  std::size_t commands() const { return splits + extracts + merges + label_creations + labellings; }
  std::size_t objects = 0, regions_before = 0, regions_after = 0;  // objects: those that count (SEG-35)
  double commands_per_object() const { return objects ? static_cast<double>(commands()) / static_cast<double>(objects) : 0.0; }
  double oce_before = 0, oce_after = 0;  // against the truth (exact OCE, SEG-30)
  // OCE of the best result the supervertices allow (each supervertex wholly in its majority
  // object): what oce_after reaches; 0 when the truth follows supervertex boundaries.
  double oce_reachable = 0;
  // Counted (non-void) vertices outside their supervertex's majority object, over the counted ones.
  double impure_vertex_fraction = 0;
};

// `doc` must be segmented; `truth` over the same mesh, its regions the objects — its unlabelled
// regions void unless `unlabelled` says otherwise (SEG-35): the annotator leaves void vertices
// wherever they are. `doc` is not changed: the annotator works on a copy.
Result<EffortReport> simulate_annotation(const model::Document& doc, const model::Document& truth,
                                         Unlabelled unlabelled = Unlabelled::void_);

}  // namespace sm::ops
