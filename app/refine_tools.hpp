#pragma once
// The app's gestures as commands: each stroke or key press becomes exactly one ops command in
// one change — the same command the CLI's merge / extract / split / label verbs run
// (ops/stroke_command.hpp, ops/refine_commands.hpp; spec/refine.md REF-50), so both record the
// same change for the same stroke.

#include <optional>
#include <vector>

#include "app/document_session.hpp"
#include "ops/stroke_command.hpp"

namespace sm::app {

using ops::StrokeTool;

// What a command did, for the status bar and the selection.
struct ToolOutcome {
  std::string message;
  std::optional<model::RegionId> region;  // the region to select afterwards
};

// Merge: the regions under the stroke. Extract: the supervertices under it leave their region.
// Split: the region under the stroke's first point, its ends forced apart. Afterwards the region
// under the stroke's first point is the one to select (the merged, extracted or split-off one).
Result<ToolOutcome> apply_stroke(DocumentSession& session, StrokeTool tool, const std::vector<model::VertexIndex>& vertices);

// Labels `region` (LabelId::none clears it).
Result<ToolOutcome> apply_label(DocumentSession& session, model::RegionId region, model::LabelId label);

}  // namespace sm::app
