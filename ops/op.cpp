// What every op shares: its name, its size, and the snapshot of a hierarchy.
#include "ops/op.hpp"

namespace sm::ops {

namespace {

template <typename T>
constexpr std::string_view kName = "?";
#define SM_OP_NAME(T) template <> constexpr std::string_view kName<T> = #T
SM_OP_NAME(ReplaceSegmentation);
SM_OP_NAME(AssignSupervertices);
SM_OP_NAME(CreateRegion);
SM_OP_NAME(DeleteRegion);
SM_OP_NAME(SetRegionLabel);
SM_OP_NAME(SetRegionNote);
SM_OP_NAME(CreateLabel);
SM_OP_NAME(DeleteLabel);
SM_OP_NAME(RenameLabel);
SM_OP_NAME(RecolorLabel);
SM_OP_NAME(SetLabelClasses);
SM_OP_NAME(AddFrame);
SM_OP_NAME(RemoveFrame);
SM_OP_NAME(SetMask);
SM_OP_NAME(PaintMask);
SM_OP_NAME(SetMetadata);
#undef SM_OP_NAME

std::size_t state_bytes(const SegmentationState& s) {
  std::size_t bytes = s.region_of_supervertex.size() * sizeof(RegionId);
  for (const auto& r : s.regions) bytes += sizeof(r) + r.annotation.note.size();
  // The segmentation itself is shared with the documents that use it; count it once per op
  // that introduces it, since history may be the only owner after later replacements.
  if (s.segmentation) bytes += s.segmentation->memory_bytes();
  return bytes;
}

std::size_t mask_bytes(const std::optional<model::Mask>& m) { return m ? m->memory_bytes() : 0; }

}  // namespace

SegmentationState SegmentationState::of(const model::Document& doc) {
  SegmentationState s;
  s.segmentation = doc.segmentation();
  s.region_of_supervertex.assign(doc.region_of_supervertex().begin(), doc.region_of_supervertex().end());
  for (RegionId id : doc.region_ids_sorted()) s.regions.push_back({id, doc.region(id)->annotation});
  return s;
}

bool SegmentationState::operator==(const SegmentationState& o) const {
  const bool same_segmentation =
      segmentation == o.segmentation ||
      (segmentation && o.segmentation && segmentation->content_hash() == o.segmentation->content_hash());
  return same_segmentation && region_of_supervertex == o.region_of_supervertex && regions == o.regions;
}

bool TileEdit::operator==(const TileEdit& o) const {
  auto same = [](const model::Mask::TilePtr& a, const model::Mask::TilePtr& b) {
    return a == b || (a && b && a->content_hash() == b->content_hash());
  };
  return tile == o.tile && same(before, o.before) && same(after, o.after);
}

std::string_view op_name(const Op& op) {
  return std::visit([](const auto& o) { return kName<std::decay_t<decltype(o)>>; }, op);
}

std::size_t memory_bytes(const Op& op) {
  return std::visit(
      [](const auto& o) -> std::size_t {
        using T = std::decay_t<decltype(o)>;
        std::size_t bytes = sizeof(Op);
        if constexpr (std::is_same_v<T, ReplaceSegmentation>) {
          bytes += state_bytes(o.before) + state_bytes(o.after);
        } else if constexpr (std::is_same_v<T, AssignSupervertices>) {
          bytes += o.supervertices.size() * (sizeof(SupervertexIndex) + 2 * sizeof(RegionId));
        } else if constexpr (std::is_same_v<T, SetRegionNote> || std::is_same_v<T, RenameLabel>) {
          bytes += o.before.size() + o.after.size();
        } else if constexpr (std::is_same_v<T, SetMask>) {
          bytes += mask_bytes(o.before) + mask_bytes(o.after);
        } else if constexpr (std::is_same_v<T, PaintMask>) {
          for (const auto& e : o.edits) bytes += sizeof(e) + e.before->memory_bytes() + e.after->memory_bytes();
        } else if constexpr (std::is_same_v<T, SetMetadata>) {
          bytes += o.key.size() + o.before.value_or("").size() + o.after.value_or("").size();
        }
        return bytes;
      },
      op);
}

}  // namespace sm::ops
