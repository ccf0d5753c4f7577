#include "ops/summary.hpp"

namespace sm::ops {

DocumentSummary summarize(const History& history) {
  const model::Document& doc = history.current();
  DocumentSummary s;
  s.vertices = doc.mesh().vertex_count();
  s.faces = doc.mesh().face_count();
  s.has_colors = doc.mesh().has_colors();
  s.has_normals = doc.mesh().has_normals();
  s.supervertices = doc.supervertex_count();
  s.regions = doc.region_count();
  for (const auto& [id, r] : doc.regions())
    if (r.annotation.label != model::LabelId::none) ++s.labelled_regions;
  for (const auto& [id, l] : doc.labels()) s.labels.push_back(l.name);
  s.frames = doc.frames().size();
  s.masks = doc.masks().size();
  s.changes = history.version();
  s.undo_title = history.undo_title();
  s.redo_title = history.redo_title();
  s.content_hash = doc.content_hash();
  return s;
}

ChangeSummary summarize(const Change& change, std::size_t index) {
  ChangeSummary s;
  s.index = index;
  s.id = change.id.to_string();
  s.parent = change.parent.to_string();
  s.author = change.author;
  s.time_ms = change.time_ms;
  s.title = change.title;
  s.gesture = change.gesture;
  s.undoes = change.undoes.size();
  for (const auto& op : change.ops) ++s.ops[std::string(op_name(op))];
  return s;
}

}  // namespace sm::ops
