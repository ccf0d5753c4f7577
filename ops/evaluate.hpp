#pragma once
// The paper's evaluations (§9) over documents: Object-level Consistency Error between a
// document's segmentation and a ground truth of the same mesh.

#include "algorithms/oce.hpp"
#include "model/document.hpp"

namespace sm::ops {

enum class Level { supervertex, region };

// How a truth region without a label counts (SEG-35): `void_` (default) — its vertices are
// ignored, as ScanNet's benchmark ignores unannotated vertices; `object` — it is an object like
// any other (every region of a truth is an object; `--count-unlabelled`).
enum class Unlabelled { void_, object };

// The truth's object of each vertex: the dense index of its region in region-id order, or −1
// (void, SEG-31) when the region has no label and `unlabelled` is `void_`. Objects are numbered
// over every region either way, so the ids of labelled regions do not depend on the rule.
// The one place the void rule lives: eval oce, eval effort and eval search call it.
std::vector<std::int32_t> truth_objects(const model::Document& truth, Unlabelled unlabelled);

struct OceRequest {
  Level level = Level::region;
  Unlabelled unlabelled = Unlabelled::void_;
  bool area_weighted = false;  // weigh vertices by a third of their faces' area
  unsigned boundary_tolerance = 0;  // face rings around the truth's object boundaries left out (SEG-34)
};

// The ground truth's regions are its objects; unsegmented truth is an error. Both documents
// must be over the same mesh (same content hash).
Result<algo::OceResult> evaluate_oce(const model::Document& doc, const model::Document& truth, const OceRequest& request);

}  // namespace sm::ops
