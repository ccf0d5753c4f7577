// Preconditions of every op (spec/ops.md). Each check names the rule it enforces.
#include <cmath>
#include <string>
#include <unordered_set>

#include "ops/change.hpp"
#include "ops/op.hpp"

namespace sm::ops {

namespace {

using model::Document;
using model::id_to_hex;
using model::raw;

std::string name_of(RegionId id) { return "region " + id_to_hex(raw(id)); }
std::string name_of(LabelId id) { return "label " + id_to_hex(raw(id)); }
std::string name_of(FrameId id) { return "frame " + id_to_hex(raw(id)); }

Error fail(ErrorCode code, std::string message, const char* rule) { return Error(code, std::move(message), rule); }

Status require_label_or_none(const Document& doc, LabelId label, const char* rule) {
  if (label != LabelId::none && !doc.label(label))
    return fail(ErrorCode::not_found, "unknown " + name_of(label), rule);
  return {};
}

Status check_label_fields(const model::Label& l, const char* rule) {
  if (l.name.empty()) return fail(ErrorCode::invalid_argument, "label name is empty", rule);
  if (l.nyu40_id && (*l.nyu40_id < 0 || *l.nyu40_id > 40))
    return fail(ErrorCode::invalid_argument, "NYU40 id " + std::to_string(*l.nyu40_id) + " is outside 0 … 40", rule);
  return {};
}

Status check_frame_fields(const model::Frame& f, const char* rule) {
  const auto& k = f.intrinsics;
  if (f.id == FrameId::none) return fail(ErrorCode::invalid_argument, "frame id is 0", rule);
  if (!model::is_valid(k))
    return fail(ErrorCode::invalid_argument, name_of(f.id) + " has invalid intrinsics (focal lengths " +
                                                 std::to_string(k.fx) + ", " + std::to_string(k.fy) + ", image " +
                                                 std::to_string(k.width) + "×" + std::to_string(k.height) + ")", rule);
  if (!std::isfinite(f.timestamp))
    return fail(ErrorCode::invalid_argument, name_of(f.id) + " has a timestamp that is not finite", rule);
  if (!model::is_rigid(f.camera_to_world))
    return fail(ErrorCode::invalid_argument, name_of(f.id) + " has a camera pose that is not a rigid transform", rule);
  for (const std::string* image : {&f.color_image, &f.depth_image})
    if (auto problem = model::image_path_problem(*image)) return fail(ErrorCode::invalid_argument, name_of(f.id) + ": " + *problem, rule);
  return {};
}

Status check_mask_fits(const Document& doc, FrameId frame, const model::Mask& mask, const char* rule) {
  const model::Frame* f = doc.frame(frame);
  if (!f) return fail(ErrorCode::not_found, "unknown " + name_of(frame), rule);
  if (mask.width() != f->intrinsics.width || mask.height() != f->intrinsics.height)
    return fail(ErrorCode::invalid_argument,
                "mask is " + std::to_string(mask.width()) + "×" + std::to_string(mask.height()) + " but " +
                    name_of(frame) + " is " + std::to_string(f->intrinsics.width) + "×" +
                    std::to_string(f->intrinsics.height), rule);
  return {};
}

bool same_optional_mask(const std::optional<model::Mask>& a, const model::Mask* b) {
  if (!a || !b) return !a && !b;
  return *a == *b;
}

struct Validator {
  const Document& doc;

  Status operator()(const ReplaceSegmentation& op) const {
    if (!(SegmentationState::of(doc) == op.before))
      return fail(ErrorCode::precondition, "the document's segmentation is not the one this op replaces", "OP-1.1");
    const auto& a = op.after;
    if (a.segmentation) {
      if (a.segmentation->vertex_count() != doc.mesh().vertex_count())
        return fail(ErrorCode::invalid_argument,
                    "new segmentation covers " + std::to_string(a.segmentation->vertex_count()) +
                        " vertices, the mesh has " + std::to_string(doc.mesh().vertex_count()), "OP-1.2");
      if (a.region_of_supervertex.size() != a.segmentation->supervertex_count())
        return fail(ErrorCode::invalid_argument,
                    "new hierarchy assigns " + std::to_string(a.region_of_supervertex.size()) + " of " +
                        std::to_string(a.segmentation->supervertex_count()) + " supervertices", "OP-1.2");
    } else if (!a.region_of_supervertex.empty()) {
      return fail(ErrorCode::invalid_argument, "supervertices assigned without a segmentation", "OP-1.2");
    }
    std::unordered_set<RegionId> ids;
    for (std::size_t i = 1; i < a.regions.size(); ++i)
      if (!(a.regions[i - 1].id < a.regions[i].id))
        return fail(ErrorCode::invalid_argument, "regions are not in ascending id order at " + std::to_string(i), "OP-1.3");
    for (const auto& r : a.regions) {
      if (r.id == RegionId::none) return fail(ErrorCode::invalid_argument, "region id 0", "OP-1.3");
      if (!ids.insert(r.id).second) return fail(ErrorCode::already_exists, name_of(r.id) + " appears twice", "OP-1.3");
      SM_TRY(require_label_or_none(doc, r.annotation.label, "OP-1.4"));
    }
    for (std::size_t s = 0; s < a.region_of_supervertex.size(); ++s)
      if (!ids.contains(a.region_of_supervertex[s]))
        return fail(ErrorCode::not_found,
                    "supervertex " + std::to_string(s) + " is assigned to unknown " + name_of(a.region_of_supervertex[s]),
                    "OP-1.3");
    return {};
  }

  Status operator()(const AssignSupervertices& op) const {
    if (op.from.size() != op.supervertices.size() || op.to.size() != op.supervertices.size())
      return fail(ErrorCode::invalid_argument, "supervertex, from and to lists differ in length", "OP-2.1");
    std::unordered_set<SupervertexIndex> seen;
    for (std::size_t i = 0; i < op.supervertices.size(); ++i) {
      const SupervertexIndex s = op.supervertices[i];
      if (s >= doc.supervertex_count())
        return fail(ErrorCode::out_of_range, "supervertex " + std::to_string(s) + " is out of range (the document has " +
                                                 std::to_string(doc.supervertex_count()) + ")", "OP-2.2");
      if (!seen.insert(s).second)
        return fail(ErrorCode::invalid_argument, "supervertex " + std::to_string(s) + " is listed twice", "OP-2.1");
      if (doc.region_of(s) != op.from[i])
        return fail(ErrorCode::precondition, "supervertex " + std::to_string(s) + " is in " + name_of(doc.region_of(s)) +
                                                 ", not " + name_of(op.from[i]), "OP-2.3");
      if (!doc.has_region(op.to[i])) return fail(ErrorCode::not_found, "unknown target " + name_of(op.to[i]), "OP-2.4");
    }
    return {};
  }

  Status operator()(const CreateRegion& op) const {
    if (op.region.id == RegionId::none) return fail(ErrorCode::invalid_argument, "region id 0", "OP-3.1");
    if (doc.has_region(op.region.id)) return fail(ErrorCode::already_exists, name_of(op.region.id) + " exists", "OP-3.1");
    return require_label_or_none(doc, op.region.annotation.label, "OP-3.2");
  }

  Status operator()(const DeleteRegion& op) const {
    const auto* r = doc.region(op.region.id);
    if (!r) return fail(ErrorCode::not_found, "unknown " + name_of(op.region.id), "OP-4.1");
    if (!r->supervertices.empty())
      return fail(ErrorCode::not_empty, name_of(op.region.id) + " still holds " + std::to_string(r->supervertices.size()) +
                                            " supervertices", "OP-4.2");
    if (!(r->annotation == op.region.annotation))
      return fail(ErrorCode::precondition, name_of(op.region.id) + " has another annotation than recorded", "OP-4.3");
    return {};
  }

  Status operator()(const SetRegionLabel& op) const {
    const auto* r = doc.region(op.region);
    if (!r) return fail(ErrorCode::not_found, "unknown " + name_of(op.region), "OP-5.1");
    if (r->annotation.label != op.before)
      return fail(ErrorCode::precondition, name_of(op.region) + " carries another label than recorded", "OP-5.2");
    return require_label_or_none(doc, op.after, "OP-5.3");
  }

  Status operator()(const SetRegionNote& op) const {
    const auto* r = doc.region(op.region);
    if (!r) return fail(ErrorCode::not_found, "unknown " + name_of(op.region), "OP-6.1");
    if (r->annotation.note != op.before)
      return fail(ErrorCode::precondition, name_of(op.region) + " has another note than recorded", "OP-6.2");
    return {};
  }

  Status operator()(const CreateLabel& op) const {
    if (op.label.id == LabelId::none) return fail(ErrorCode::invalid_argument, "label id 0", "OP-7.1");
    if (doc.label(op.label.id)) return fail(ErrorCode::already_exists, name_of(op.label.id) + " exists", "OP-7.1");
    SM_TRY(check_label_fields(op.label, "OP-7.2"));
    if (doc.label_by_name(op.label.name))
      return fail(ErrorCode::already_exists, "a label named \"" + op.label.name + "\" exists", "OP-7.3");
    return {};
  }

  Status operator()(const DeleteLabel& op) const {
    const auto* l = doc.label(op.label.id);
    if (!l) return fail(ErrorCode::not_found, "unknown " + name_of(op.label.id), "OP-8.1");
    if (!(*l == op.label)) return fail(ErrorCode::precondition, "label \"" + l->name + "\" differs from the record", "OP-8.2");
    for (const auto& [id, r] : doc.regions())
      if (r.annotation.label == op.label.id)
        return fail(ErrorCode::not_empty, "label \"" + l->name + "\" is still used by " + name_of(id), "OP-8.3");
    return {};
  }

  Status operator()(const RenameLabel& op) const {
    const auto* l = doc.label(op.label);
    if (!l) return fail(ErrorCode::not_found, "unknown " + name_of(op.label), "OP-9.1");
    if (l->name != op.before) return fail(ErrorCode::precondition, "label is named \"" + l->name + "\", not \"" + op.before + "\"", "OP-9.2");
    if (op.after.empty()) return fail(ErrorCode::invalid_argument, "label name is empty", "OP-9.3");
    const auto* other = doc.label_by_name(op.after);
    if (other && other->id != op.label)
      return fail(ErrorCode::already_exists, "a label named \"" + op.after + "\" exists", "OP-9.3");
    return {};
  }

  Status operator()(const RecolorLabel& op) const {
    const auto* l = doc.label(op.label);
    if (!l) return fail(ErrorCode::not_found, "unknown " + name_of(op.label), "OP-10.1");
    if (l->color != op.before) return fail(ErrorCode::precondition, "label \"" + l->name + "\" has another colour than recorded", "OP-10.2");
    return {};
  }

  Status operator()(const SetLabelClasses& op) const {
    const auto* l = doc.label(op.label);
    if (!l) return fail(ErrorCode::not_found, "unknown " + name_of(op.label), "OP-11.1");
    if (l->nyu40_id != op.nyu40_before || l->scannet_id != op.scannet_before)
      return fail(ErrorCode::precondition, "label \"" + l->name + "\" has other class ids than recorded", "OP-11.2");
    model::Label changed = *l;
    changed.nyu40_id = op.nyu40_after;
    return check_label_fields(changed, "OP-11.3");
  }

  Status operator()(const AddFrame& op) const {
    if (op.position > doc.frames().size())
      return fail(ErrorCode::out_of_range, "frame position " + std::to_string(op.position) + " is beyond the " +
                                               std::to_string(doc.frames().size()) + " frames", "OP-12.1");
    if (doc.frame(op.frame.id)) return fail(ErrorCode::already_exists, name_of(op.frame.id) + " exists", "OP-12.2");
    return check_frame_fields(op.frame, "OP-12.3");
  }

  Status operator()(const RemoveFrame& op) const {
    if (op.position >= doc.frames().size())
      return fail(ErrorCode::out_of_range, "frame position " + std::to_string(op.position) + " is beyond the " +
                                               std::to_string(doc.frames().size()) + " frames", "OP-13.1");
    if (!(doc.frames()[op.position] == op.frame))
      return fail(ErrorCode::precondition, "the frame at position " + std::to_string(op.position) + " is not " +
                                               name_of(op.frame.id) + " as recorded", "OP-13.2");
    if (doc.mask(op.frame.id)) return fail(ErrorCode::not_empty, name_of(op.frame.id) + " still has a mask", "OP-13.3");
    return {};
  }

  Status operator()(const SetMask& op) const {
    if (!doc.frame(op.frame)) return fail(ErrorCode::not_found, "unknown " + name_of(op.frame), "OP-14.1");
    if (!same_optional_mask(op.before, doc.mask(op.frame)))
      return fail(ErrorCode::precondition, "the mask of " + name_of(op.frame) + " is not the one recorded", "OP-14.2");
    if (op.after) SM_TRY(check_mask_fits(doc, op.frame, *op.after, "OP-14.3"));
    return {};
  }

  Status operator()(const PaintMask& op) const {
    const model::Mask* mask = doc.mask(op.frame);
    if (!mask) return fail(ErrorCode::not_found, name_of(op.frame) + " has no mask to paint", "OP-15.1");
    std::unordered_set<std::uint32_t> seen;
    for (const auto& e : op.edits) {
      if (e.tile >= mask->tile_count())
        return fail(ErrorCode::out_of_range, "tile " + std::to_string(e.tile) + " is out of range (the mask has " +
                                                 std::to_string(mask->tile_count()) + ")", "OP-15.2");
      if (!seen.insert(e.tile).second)
        return fail(ErrorCode::invalid_argument, "tile " + std::to_string(e.tile) + " is edited twice", "OP-15.2");
      if (!e.before || !e.after) return fail(ErrorCode::invalid_argument, "tile edit without content", "OP-15.3");
      if (mask->tile(e.tile)->content_hash() != e.before->content_hash())
        return fail(ErrorCode::precondition, "tile " + std::to_string(e.tile) + " of " + name_of(op.frame) +
                                                 " differs from the record", "OP-15.4");
    }
    return {};
  }

  Status operator()(const SetMetadata& op) const {
    if (op.key.empty()) return fail(ErrorCode::invalid_argument, "metadata key is empty", "OP-16.1");
    const auto& md = doc.metadata();
    auto it = md.find(op.key);
    const std::optional<std::string> current = it == md.end() ? std::nullopt : std::optional(it->second);
    if (current != op.before)
      return fail(ErrorCode::precondition, "metadata \"" + op.key + "\" differs from the record", "OP-16.2");
    return {};
  }
};

}  // namespace

// CHG-5: the texts an op brings into the document, each named for the error. (Before-states
// are the document's own text: a delete or an undo never fails on them.)
struct TextChecker {
  Status operator()(const ReplaceSegmentation& op) const {
    for (const auto& r : op.after.regions) SM_TRY(check_text(r.annotation.note, "note of " + name_of(r.id)));
    return {};
  }
  Status operator()(const CreateRegion& op) const { return check_text(op.region.annotation.note, "note"); }
  Status operator()(const SetRegionNote& op) const { return check_text(op.after, "note"); }
  Status operator()(const CreateLabel& op) const { return check_text(op.label.name, "label name"); }
  Status operator()(const RenameLabel& op) const { return check_text(op.after, "label name"); }
  Status operator()(const AddFrame& op) const {
    SM_TRY(check_text(op.frame.color_image, "colour image path"));
    return check_text(op.frame.depth_image, "depth image path");
  }
  Status operator()(const SetMetadata& op) const {
    SM_TRY(check_text(op.key, "metadata key"));
    if (op.after) SM_TRY(check_text(*op.after, "metadata value"));
    return {};
  }
  template <typename Other>
  Status operator()(const Other&) const {
    return {};
  }
};

Status validate(const model::Document& doc, const Op& op) {
  Status status = std::visit(TextChecker{}, op);
  if (status) status = std::visit(Validator{doc}, op);
  if (!status) status.error().within(std::string(op_name(op)));
  return status;
}

}  // namespace sm::ops
