#include "ops/mask_edit.hpp"

#include "algorithms/polygon_fill.hpp"

namespace sm::ops {

std::string MaskEdit::validate() const {
  if (shape == Shape::polygon && points.size() < 3) return "a polygon needs at least 3 points";
  if (shape == Shape::brush && points.empty()) return "a brush stroke needs at least 1 point";
  if (radius < 0 || radius > 1000) return "the brush radius must be 0 … 1000 pixels";
  return {};
}

Result<std::size_t> edit_mask(ChangeBuilder& b, const MaskEdit& edit) {
  if (auto problem = edit.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  const auto& doc = b.document();
  if (edit.frame >= doc.frames().size())
    return Error(ErrorCode::out_of_range, "frame " + std::to_string(edit.frame) + " does not exist (the document has " +
                                              std::to_string(doc.frames().size()) + " frames)");
  if (edit.region != RegionId::none && !doc.has_region(edit.region))
    return Error(ErrorCode::not_found, "region " + model::id_to_hex(raw(edit.region)) + " does not exist");
  const model::Frame& frame = doc.frames()[edit.frame];
  const int w = static_cast<int>(frame.intrinsics.width), h = static_cast<int>(frame.intrinsics.height);
  const auto covered = edit.shape == MaskEdit::Shape::polygon ? algo::polygon_pixels(w, h, edit.points)
                                                               : algo::brush_pixels(w, h, edit.points, edit.radius);
  if (!doc.mask(frame.id)) SM_TRY(b.set_mask(frame.id, model::Mask::filled(frame.intrinsics.width, frame.intrinsics.height)));
  const model::Mask& mask = *doc.mask(frame.id);
  std::vector<ChangeBuilder::Pixel> pixels;
  for (const auto& p : covered) {
    const auto x = static_cast<std::uint32_t>(p.x), y = static_cast<std::uint32_t>(p.y);
    if (mask.at(x, y) != edit.region) pixels.push_back({x, y, edit.region});
  }
  if (!pixels.empty()) SM_TRY(b.paint_mask(frame.id, pixels));
  return pixels.size();
}

}  // namespace sm::ops
