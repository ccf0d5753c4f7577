#pragma once
// The paper's evaluations (§9) over documents: Object-level Consistency Error between a
// document's segmentation and a ground truth of the same mesh.

#include "algorithms/oce.hpp"
#include "model/document.hpp"

namespace sm::ops {

enum class Level { supervertex, region };

struct OceRequest {
  Level level = Level::region;
  bool area_weighted = false;  // weigh vertices by a third of their faces' area
  unsigned boundary_tolerance = 0;  // face rings around the truth's object boundaries left out (SEG-34)
};

// The ground truth's regions are its objects; unsegmented truth is an error. Both documents
// must be over the same mesh (same content hash).
Result<algo::OceResult> evaluate_oce(const model::Document& doc, const model::Document& truth, const OceRequest& request);

}  // namespace sm::ops
