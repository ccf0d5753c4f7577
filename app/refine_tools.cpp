#include "app/refine_tools.hpp"

namespace sm::app {

namespace {
Status ready(const DocumentSession& session) {
  if (!session.is_open()) return Error(ErrorCode::precondition, "no document is open");
  return {};
}
}  // namespace

Result<ToolOutcome> apply_stroke(DocumentSession& session, StrokeTool tool, const std::vector<model::VertexIndex>& vertices) {
  SM_TRY(ready(session));
  if (vertices.empty()) return Error(ErrorCode::invalid_argument, "the stroke touches no surface");
  if (!session.document().is_segmented())
    return Error(ErrorCode::precondition, "the document is not segmented (Tools ▸ Segment first)");
  auto done = session.run(ops::stroke_command(tool, ops::VertexStroke{vertices}));
  if (!done) return done.error();
  ToolOutcome out;
  out.message = done->change->title;
  const model::Document& doc = session.document();
  out.region = doc.region_of(doc.segmentation()->supervertex_of(vertices.front()));
  return out;
}

Result<ToolOutcome> apply_label(DocumentSession& session, model::RegionId region, model::LabelId label) {
  SM_TRY(ready(session));
  const bool clear = label == model::LabelId::none;
  if (!clear && !session.document().label(label)) return Error(ErrorCode::not_found, "no such label");
  ops::RegionChoice choice;
  choice.regions = {region};
  // By id: the command names the change by the label's name (OP-30), as the CLI's `label` does.
  const std::string which = clear ? std::string() : model::id_to_hex(raw(label));
  auto done = session.run(ops::label_command(std::move(choice), which, std::nullopt, clear));
  if (!done) return done.error();
  return ToolOutcome{done->change->title, region};
}

}  // namespace sm::app
