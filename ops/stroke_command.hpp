#pragma once
// The stroke → command glue, one piece for every front end (spec/refine.md REF-50 … REF-52): the
// app's drag, the CLI's merge / extract / split verbs with a stroke and the Python module's
// stroke arguments all resolve a stroke here, so the same stroke records the same change (same
// title, same ops) whoever drew it, and the app's live preview shows exactly what it will touch.

#include <vector>

#include "ops/refine.hpp"
#include "ops/refine_commands.hpp"

namespace sm::ops {

// The three stroke tools of paper §6.
enum class StrokeTool { merge, extract, split };
const char* tool_name(StrokeTool tool);  // "Merge", "Extract", "Split"

// What a stroke drawn with `tool` will touch when it is committed (REF-51):
// merge — the regions under it; extract — the supervertices under it; split — the region under
// its first point (all of whose supervertices the split may move) and the two end supervertices.
struct StrokeTouch {
  std::vector<RegionId> regions;                      // highlighted whole
  std::vector<model::SupervertexIndex> supervertices;  // highlighted alone
};
Result<StrokeTouch> stroke_touch(const model::Document& doc, StrokeTool tool, const Stroke& stroke);

// REF-50: the command a stroke drawn with `tool` runs — merge_command, extract_command or
// split_command on the stroke (split with `split_gamma`).
EditCommand stroke_command(StrokeTool tool, Stroke stroke, double split_gamma = SplitRequest{}.gamma);

}  // namespace sm::ops
