// Applying validated ops: each a handful of DocumentEditor primitives.
#include "model/document_editor.hpp"
#include "ops/op.hpp"

namespace sm::ops {

namespace {

struct Applier {
  model::DocumentEditor edit;
  const model::Document& doc;

  void operator()(const ReplaceSegmentation& op) {
    edit.set_segmentation(op.after.segmentation, op.after.region_of_supervertex, op.after.regions);
  }
  void operator()(const AssignSupervertices& op) {
    for (std::size_t i = 0; i < op.supervertices.size(); ++i) edit.move_supervertex(op.supervertices[i], op.to[i]);
  }
  void operator()(const CreateRegion& op) { edit.insert_region(op.region); }
  void operator()(const DeleteRegion& op) { edit.erase_region(op.region.id); }
  void operator()(const SetRegionLabel& op) {
    auto a = doc.region(op.region)->annotation;
    a.label = op.after;
    edit.set_region_annotation(op.region, std::move(a));
  }
  void operator()(const SetRegionNote& op) {
    auto a = doc.region(op.region)->annotation;
    a.note = op.after;
    edit.set_region_annotation(op.region, std::move(a));
  }
  void operator()(const CreateLabel& op) { edit.put_label(op.label); }
  void operator()(const DeleteLabel& op) { edit.erase_label(op.label.id); }
  void operator()(const RenameLabel& op) { put_changed(op.label, [&](model::Label& l) { l.name = op.after; }); }
  void operator()(const RecolorLabel& op) { put_changed(op.label, [&](model::Label& l) { l.color = op.after; }); }
  void operator()(const SetLabelClasses& op) {
    put_changed(op.label, [&](model::Label& l) {
      l.nyu40_id = op.nyu40_after;
      l.scannet_id = op.scannet_after;
    });
  }
  void operator()(const AddFrame& op) { edit.insert_frame(op.position, op.frame); }
  void operator()(const RemoveFrame& op) { edit.erase_frame(op.position); }
  void operator()(const SetMask& op) { edit.set_mask(op.frame, op.after); }
  void operator()(const PaintMask& op) {
    for (const auto& e : op.edits) edit.set_mask_tile(op.frame, e.tile, e.after);
  }
  void operator()(const SetMetadata& op) { edit.set_metadata(op.key, op.after); }

  template <typename Change>
  void put_changed(LabelId id, Change change) {
    model::Label l = *doc.label(id);
    change(l);
    edit.put_label(l);
  }
};

}  // namespace

void apply_op(model::Document& doc, const Op& op) { std::visit(Applier{model::DocumentEditor(doc), doc}, op); }

}  // namespace sm::ops
