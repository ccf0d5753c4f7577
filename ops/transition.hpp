#pragma once
// The ops that take one document to another over the same mesh — what a merge change records
// (spec/merge.md MRG-31). Entities keep their ids, so the target's regions, labels and frames
// appear under the ids they have there.

#include "ops/change_builder.hpp"
#include "ops/history.hpp"

namespace sm::ops {

// Adds to `b` ops that make its document equal (content hash) to `target`. `target` must be
// over the same mesh. Fails, adding nothing, only when it cannot (different meshes); an
// internal disagreement after the ops is reported as an error, never left in the document.
Status add_transition(ChangeBuilder& b, const model::Document& target);

// Fills `change`'s ops with the transition from `history`'s current state to `target` and
// commits it: how a merge or a vote records its result as one change. `what` names the step in
// an error ("recording the merge change").
Status commit_transition(History& history, Change change, const model::Document& target, const std::string& what);

}  // namespace sm::ops
