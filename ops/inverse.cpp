// The inverse of every op: swap before and after, or swap the paired create/delete ops.
#include "ops/op.hpp"

namespace sm::ops {

namespace {

struct Inverter {
  Op operator()(const ReplaceSegmentation& op) const { return ReplaceSegmentation{op.after, op.before}; }
  Op operator()(const AssignSupervertices& op) const { return AssignSupervertices{op.supervertices, op.to, op.from}; }
  Op operator()(const CreateRegion& op) const { return DeleteRegion{op.region}; }
  Op operator()(const DeleteRegion& op) const { return CreateRegion{op.region}; }
  Op operator()(const SetRegionLabel& op) const { return SetRegionLabel{op.region, op.after, op.before}; }
  Op operator()(const SetRegionNote& op) const { return SetRegionNote{op.region, op.after, op.before}; }
  Op operator()(const CreateLabel& op) const { return DeleteLabel{op.label}; }
  Op operator()(const DeleteLabel& op) const { return CreateLabel{op.label}; }
  Op operator()(const RenameLabel& op) const { return RenameLabel{op.label, op.after, op.before}; }
  Op operator()(const RecolorLabel& op) const { return RecolorLabel{op.label, op.after, op.before}; }
  Op operator()(const SetLabelClasses& op) const {
    return SetLabelClasses{op.label, op.nyu40_after, op.nyu40_before, op.scannet_after, op.scannet_before};
  }
  Op operator()(const AddFrame& op) const { return RemoveFrame{op.position, op.frame}; }
  Op operator()(const RemoveFrame& op) const { return AddFrame{op.position, op.frame}; }
  Op operator()(const SetMask& op) const { return SetMask{op.frame, op.after, op.before}; }
  Op operator()(const PaintMask& op) const {
    PaintMask inv{op.frame, {}};
    inv.edits.reserve(op.edits.size());
    for (const auto& e : op.edits) inv.edits.push_back({e.tile, e.after, e.before});
    return inv;
  }
  Op operator()(const SetMetadata& op) const { return SetMetadata{op.key, op.after, op.before}; }
};

}  // namespace

Op inverse(const Op& op) { return std::visit(Inverter{}, op); }

}  // namespace sm::ops
