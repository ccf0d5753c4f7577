#include "ops/stroke_command.hpp"

namespace sm::ops {

const char* tool_name(StrokeTool tool) {
  switch (tool) {
    case StrokeTool::merge: return "Merge";
    case StrokeTool::extract: return "Extract";
    case StrokeTool::split: return "Split";
  }
  return "Stroke";
}

Result<StrokeTouch> stroke_touch(const model::Document& doc, StrokeTool tool, const Stroke& stroke) {
  StrokeTouch touch;
  switch (tool) {
    case StrokeTool::merge: {
      // The very function merge_command resolves its stroke with: the preview cannot differ.
      auto regions = stroke_regions(doc, stroke);
      if (!regions) return regions.error();
      touch.regions = std::move(*regions);
      return touch;
    }
    case StrokeTool::extract: {
      auto supervertices = stroke_supervertices(doc, stroke);
      if (!supervertices) return supervertices.error();
      touch.supervertices = std::move(*supervertices);
      return touch;
    }
    case StrokeTool::split: {
      // split_command's ends: the supervertices under the first and last points.
      auto vertices = stroke_vertices(doc, stroke);
      if (!vertices) return vertices.error();
      if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document is not segmented (run segment first)");
      const auto& seg = *doc.segmentation();
      const auto first = seg.supervertex_of(vertices->front()), last = seg.supervertex_of(vertices->back());
      touch.regions.push_back(doc.region_of(first));
      touch.supervertices.push_back(first);
      if (last != first) touch.supervertices.push_back(last);
      return touch;
    }
  }
  return Error(ErrorCode::invalid_argument, "unknown stroke tool");
}

EditCommand stroke_command(StrokeTool tool, Stroke stroke, double split_gamma) {
  switch (tool) {
    case StrokeTool::merge: {
      RegionChoice choice;
      choice.stroke = std::move(stroke);
      return merge_command(std::move(choice));
    }
    case StrokeTool::extract: return extract_command({}, std::move(stroke));
    case StrokeTool::split: return split_command(std::nullopt, std::move(stroke), split_gamma);
  }
  return merge_command({});
}

}  // namespace sm::ops
