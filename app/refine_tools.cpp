#include "app/refine_tools.hpp"

#include "ops/refine.hpp"
#include "ops/stroke.hpp"

namespace sm::app {

namespace {
std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}
}  // namespace

Result<ToolOutcome> apply_stroke(DocumentSession& session, StrokeTool tool, const std::vector<model::VertexIndex>& vertices) {
  if (!session.is_open()) return Error(ErrorCode::precondition, "no document is open");
  if (vertices.empty()) return Error(ErrorCode::invalid_argument, "the stroke touches no surface");
  const model::Document& doc = session.document();
  if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document is not segmented (Tools ▸ Segment first)");
  const ops::Stroke stroke = ops::VertexStroke{vertices};
  ToolOutcome out;
  switch (tool) {
    case StrokeTool::merge: {
      auto regions = ops::stroke_regions(doc, stroke);
      if (!regions) return regions.error();
      if (regions->size() < 2) return Error(ErrorCode::precondition, "a merge stroke must cross at least two regions");
      const std::string title = "Merge " + plural(regions->size(), "region", "regions");
      model::RegionId target = model::RegionId::none;
      SM_TRY(session.edit(title, [&](ops::ChangeBuilder& b) -> Status {
        auto merged = ops::merge_regions(b, *regions);
        if (!merged) return merged.error();
        target = *merged;
        return {};
      }));
      out.message = title;
      out.region = target;
      return out;
    }
    case StrokeTool::extract: {
      auto supervertices = ops::stroke_supervertices(doc, stroke);
      if (!supervertices) return supervertices.error();
      const std::string title = "Extract " + plural(supervertices->size(), "supervertex", "supervertices");
      model::RegionId created = model::RegionId::none;
      SM_TRY(session.edit(title, [&](ops::ChangeBuilder& b) -> Status {
        auto id = ops::extract_supervertices(b, *supervertices);
        if (!id) return id.error();
        created = *id;
        return {};
      }));
      out.message = title;
      out.region = created;
      return out;
    }
    case StrokeTool::split: {
      const auto& seg = *doc.segmentation();
      ops::SplitRequest request;
      request.first = seg.supervertex_of(vertices.front());
      request.last = seg.supervertex_of(vertices.back());
      ops::SplitReport report;
      SM_TRY(session.edit("Split region", [&](ops::ChangeBuilder& b) -> Status {
        auto r = ops::split_region(b, request);
        if (!r) return r.error();
        report = *r;
        return {};
      }));
      out.message = "Split a region of " + plural(report.supervertices, "supervertex", "supervertices") + " into " +
                    std::to_string(report.created.size() + 1) + " parts";
      out.region = report.region;
      return out;
    }
  }
  return Error(ErrorCode::invalid_argument, "unknown tool");
}

Result<ToolOutcome> apply_label(DocumentSession& session, model::RegionId region, model::LabelId label) {
  if (!session.is_open()) return Error(ErrorCode::precondition, "no document is open");
  const model::Label* l = session.document().label(label);
  if (label != model::LabelId::none && !l) return Error(ErrorCode::not_found, "no such label");
  const std::string title = l ? "Label " + l->name : "Clear label";
  SM_TRY(session.edit(title, [&](ops::ChangeBuilder& b) -> Status { return ops::label_region(b, region, label); }));
  return ToolOutcome{title, region};
}

}  // namespace sm::app
