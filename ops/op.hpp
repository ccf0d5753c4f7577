#pragma once
// The op catalogue (spec/ops.md). Each op is plain data that carries the before-state it
// overwrites, so inverse(op) needs no document and validate(doc, op) can check that the
// document really is in the state the op was recorded against. Ops record results, never
// parameters of an algorithm: replay is deterministic and never re-runs one.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "model/document.hpp"

namespace sm::ops {

using model::FrameId;
using model::LabelId;
using model::RegionId;
using model::SupervertexIndex;

// The whole hierarchy above the mesh: what ReplaceSegmentation swaps.
struct SegmentationState {
  std::shared_ptr<const model::Segmentation> segmentation;  // null: unsegmented
  std::vector<RegionId> region_of_supervertex;              // one per supervertex
  std::vector<model::RegionRecord> regions;                 // ascending by id

  static SegmentationState of(const model::Document& doc);
  bool operator==(const SegmentationState& o) const;
};

// OP-1: replace supervertices and regions wholesale (automatic segmentation, import).
struct ReplaceSegmentation {
  SegmentationState before, after;
  bool operator==(const ReplaceSegmentation&) const = default;
};

// OP-2: move supervertices between existing regions; from[i] is where supervertices[i] was.
struct AssignSupervertices {
  std::vector<SupervertexIndex> supervertices;
  std::vector<RegionId> from;
  std::vector<RegionId> to;
  bool operator==(const AssignSupervertices&) const = default;
};

// OP-3 / OP-4: an empty region comes into being / goes away.
struct CreateRegion {
  model::RegionRecord region;
  bool operator==(const CreateRegion&) const = default;
};
struct DeleteRegion {
  model::RegionRecord region;
  bool operator==(const DeleteRegion&) const = default;
};

// OP-5 / OP-6: annotate a region.
struct SetRegionLabel {
  RegionId region = RegionId::none;
  LabelId before = LabelId::none, after = LabelId::none;
  bool operator==(const SetRegionLabel&) const = default;
};
struct SetRegionNote {
  RegionId region = RegionId::none;
  std::string before, after;
  bool operator==(const SetRegionNote&) const = default;
};

// OP-7 … OP-11: the label set.
struct CreateLabel {
  model::Label label;
  bool operator==(const CreateLabel&) const = default;
};
struct DeleteLabel {
  model::Label label;
  bool operator==(const DeleteLabel&) const = default;
};
struct RenameLabel {
  LabelId label = LabelId::none;
  std::string before, after;
  bool operator==(const RenameLabel&) const = default;
};
struct RecolorLabel {
  LabelId label = LabelId::none;
  model::Rgb8 before{}, after{};
  bool operator==(const RecolorLabel&) const = default;
};
struct SetLabelClasses {
  LabelId label = LabelId::none;
  std::optional<int> nyu40_before, nyu40_after;
  std::optional<int> scannet_before, scannet_after;
  bool operator==(const SetLabelClasses&) const = default;
};

// OP-12 / OP-13: frames, addressed by position in capture order.
struct AddFrame {
  std::uint32_t position = 0;
  model::Frame frame;
  bool operator==(const AddFrame&) const = default;
};
struct RemoveFrame {
  std::uint32_t position = 0;
  model::Frame frame;
  bool operator==(const RemoveFrame&) const = default;
};

// OP-14: set, replace or remove the whole mask of a frame.
struct SetMask {
  FrameId frame = FrameId::none;
  std::optional<model::Mask> before, after;
  bool operator==(const SetMask&) const = default;
};

// OP-15: paint a mask: the tiles a stroke touched, before and after.
struct TileEdit {
  std::uint32_t tile = 0;
  model::Mask::TilePtr before, after;
  bool operator==(const TileEdit& o) const;
};
struct PaintMask {
  FrameId frame = FrameId::none;
  std::vector<TileEdit> edits;  // distinct tiles
  bool operator==(const PaintMask&) const = default;
};

// OP-16: document metadata (scene id, sensor, notes); nullopt = key absent.
struct SetMetadata {
  std::string key;
  std::optional<std::string> before, after;
  bool operator==(const SetMetadata&) const = default;
};

using Op = std::variant<ReplaceSegmentation, AssignSupervertices, CreateRegion, DeleteRegion, SetRegionLabel,
                        SetRegionNote, CreateLabel, DeleteLabel, RenameLabel, RecolorLabel, SetLabelClasses, AddFrame,
                        RemoveFrame, SetMask, PaintMask, SetMetadata>;

// The op's catalogue name ("AssignSupervertices"), as logs and errors print it.
std::string_view op_name(const Op& op);

// Checks every precondition of `op` against `doc` (spec/ops.md, OP-n); the error names the
// offending entity. Never changes the document.
Status validate(const model::Document& doc, const Op& op);

// Applies a validated op. Calling it on an op that did not validate is a bug.
void apply_op(model::Document& doc, const Op& op);

// The op that undoes `op`; pure, and inverse(inverse(op)) == op.
Op inverse(const Op& op);

// Bytes the op holds beyond what it shares with the document (for history accounting).
std::size_t memory_bytes(const Op& op);

}  // namespace sm::ops
