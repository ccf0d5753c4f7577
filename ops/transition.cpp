#include "ops/transition.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace sm::ops {

namespace {

using model::Document;
using model::Frame;
using model::Label;

// A name no label has: the label's id in brackets (ids are unique, and INV-7 allows any
// non-empty name), used to step a label aside when a name it must give up is needed.
std::string parked_name(LabelId id) { return "\u2060parked " + model::id_to_hex(raw(id)); }

// Frees `name` for `owner`: another label holding it is renamed aside first.
Status free_name(ChangeBuilder& b, const std::string& name, LabelId owner) {
  const Label* holder = b.document().label_by_name(name);
  if (holder && holder->id != owner) return b.rename_label(holder->id, parked_name(holder->id));
  return {};
}

Status transition_labels_in(ChangeBuilder& b, const Document& target) {
  for (const auto& [id, want] : target.labels()) {
    const Label* have = b.document().label(id);
    if (!have) {
      SM_TRY(free_name(b, want.name, id));
      SM_TRY(b.add(CreateLabel{want}));
      continue;
    }
    if (have->name != want.name) {
      SM_TRY(free_name(b, want.name, id));
      SM_TRY(b.rename_label(id, want.name));
    }
    if (b.document().label(id)->color != want.color) SM_TRY(b.recolor_label(id, want.color));
    const Label* now = b.document().label(id);
    if (now->nyu40_id != want.nyu40_id || now->scannet_id != want.scannet_id)
      SM_TRY(b.set_label_classes(id, want.nyu40_id, want.scannet_id));
  }
  return {};
}

Status transition_hierarchy(ChangeBuilder& b, const Document& target) {
  const Document& doc = b.document();
  const bool same_segmentation =
      doc.is_segmented() == target.is_segmented() &&
      (!doc.is_segmented() || doc.segmentation()->content_hash() == target.segmentation()->content_hash());
  if (!same_segmentation) return b.add(ReplaceSegmentation{SegmentationState::of(doc), SegmentationState::of(target)});
  for (const RegionId id : target.region_ids_sorted())
    if (!doc.has_region(id)) SM_TRY(b.add(CreateRegion{{id, target.region(id)->annotation}}));
  std::map<RegionId, std::vector<SupervertexIndex>> moves;
  for (std::size_t s = 0; s < target.supervertex_count(); ++s) {
    const auto sv = static_cast<SupervertexIndex>(s);
    if (b.document().region_of(sv) != target.region_of(sv)) moves[target.region_of(sv)].push_back(sv);
  }
  for (const auto& [to, svs] : moves) SM_TRY(b.assign(svs, to));
  for (const RegionId id : target.region_ids_sorted()) {
    const auto& want = target.region(id)->annotation;
    SM_TRY(b.set_region_label(id, want.label));
    SM_TRY(b.set_region_note(id, want.note));
  }
  for (const RegionId id : b.document().region_ids_sorted())
    if (!target.has_region(id)) SM_TRY(b.delete_region(id));
  return {};
}

Status transition_labels_out(ChangeBuilder& b, const Document& target) {
  std::vector<LabelId> gone;
  for (const auto& [id, label] : b.document().labels())
    if (!target.label(id)) gone.push_back(id);
  for (const LabelId id : gone) SM_TRY(b.delete_label(id));
  return {};
}

// Frames: those the target lacks, or holds differently, or whose order would have to change,
// are removed; then the target's missing frames are added at their positions.
Status transition_frames(ChangeBuilder& b, const Document& target) {
  std::set<FrameId> keep;
  std::size_t last = 0;
  bool any = false;
  for (const Frame& f : target.frames()) {
    const auto at = b.document().frame_position(f.id);
    if (!at || !(b.document().frames()[*at] == f)) continue;
    if (any && *at < last) continue;  // out of order: re-added below
    keep.insert(f.id);
    last = *at;
    any = true;
  }
  std::vector<FrameId> remove;
  for (const Frame& f : b.document().frames())
    if (!keep.contains(f.id)) remove.push_back(f.id);
  for (const FrameId id : remove) SM_TRY(b.remove_frame(id));
  for (std::size_t i = 0; i < target.frames().size(); ++i) {
    const Frame& f = target.frames()[i];
    if (!b.document().frame(f.id)) SM_TRY(b.add(AddFrame{static_cast<std::uint32_t>(i), f}));
  }
  return {};
}

Status transition_masks(ChangeBuilder& b, const Document& target) {
  std::set<FrameId> frames;
  for (const auto& [id, m] : b.document().masks()) frames.insert(id);
  for (const auto& [id, m] : target.masks()) frames.insert(id);
  for (const FrameId id : frames) {
    const model::Mask* have = b.document().mask(id);
    const model::Mask* want = target.mask(id);
    if (have && want && *have == *want) continue;
    if (have && want && have->width() == want->width() && have->height() == want->height()) {
      PaintMask paint{id, {}};
      for (std::size_t t = 0; t < have->tile_count(); ++t)
        if (have->tile(t)->content_hash() != want->tile(t)->content_hash())
          paint.edits.push_back({static_cast<std::uint32_t>(t), have->tile(t), want->tile(t)});
      SM_TRY(b.add(std::move(paint)));
      continue;
    }
    SM_TRY(b.set_mask(id, want ? std::optional(*want) : std::nullopt));
  }
  return {};
}

Status transition_metadata(ChangeBuilder& b, const Document& target) {
  std::set<std::string> keys;
  for (const auto& [k, v] : b.document().metadata()) keys.insert(k);
  for (const auto& [k, v] : target.metadata()) keys.insert(k);
  for (const auto& key : keys) {
    const auto it = target.metadata().find(key);
    const std::optional<std::string> want = it == target.metadata().end() ? std::nullopt : std::optional(it->second);
    SM_TRY(b.set_metadata(key, want));
  }
  return {};
}

}  // namespace

Status add_transition(ChangeBuilder& b, const model::Document& target) {
  if (b.document().mesh().content_hash() != target.mesh().content_hash())
    return Error(ErrorCode::invalid_argument, "the documents are not over the same mesh");
  SM_TRY(transition_labels_in(b, target));
  SM_TRY(transition_hierarchy(b, target));
  SM_TRY(transition_labels_out(b, target));
  SM_TRY(transition_frames(b, target));
  SM_TRY(transition_masks(b, target));
  SM_TRY(transition_metadata(b, target));
  if (b.document().content_hash() != target.content_hash())
    return Error(ErrorCode::conflict, "internal: the transition did not reach the target state (content hashes differ)");
  return {};
}

Status commit_transition(History& history, Change change, const model::Document& target, const std::string& what) {
  {
    model::Document scratch = history.current();
    ChangeBuilder b(scratch, change.id);
    Status reached = add_transition(b, target);
    if (!reached) {
      b.rollback();
      return reached.error();
    }
    change.ops = b.finish();
  }
  auto committed = history.commit(std::move(change));
  if (!committed) return committed.error().within(what);
  return {};
}

}  // namespace sm::ops
