// Every op kind rejects each kind of bad input with a message naming the entity and the
// rule, and leaves the document unchanged (spec/ops.md).
#include "tests/ops/fixture.hpp"

using namespace sm;
using namespace sm::ops;
using namespace sm::model;
using sm::testing::check_rejected;

namespace {
struct Fixture {
  History history = testing::ops_fixture();
  const Document& doc = history.current();
  RegionId region(std::size_t i) const { return doc.region_ids_sorted().at(i); }
  LabelId label(std::size_t i) const {
    auto it = doc.labels().begin();
    std::advance(it, static_cast<std::ptrdiff_t>(i));
    return it->first;
  }
  const Frame& frame(std::size_t i) const { return doc.frames().at(i); }
};
}  // namespace

TEST_CASE_FIXTURE(Fixture, "OP-1: ReplaceSegmentation rejects a stale before-state and malformed after-states") {
  ReplaceSegmentation op{SegmentationState::of(doc), SegmentationState::of(doc)};
  op.before.region_of_supervertex[0] = RegionId{12345};
  check_rejected(doc, op, "OP-1.1", "not the one this op replaces");

  op = ReplaceSegmentation{SegmentationState::of(doc), SegmentationState::of(doc)};
  op.after.segmentation = testing::block_segmentation(8, 8, 4);
  check_rejected(doc, op, "OP-1.2", "covers 64 vertices");

  op = ReplaceSegmentation{SegmentationState::of(doc), SegmentationState::of(doc)};
  op.after.region_of_supervertex.pop_back();
  check_rejected(doc, op, "OP-1.2", "15 of 16");

  op = ReplaceSegmentation{SegmentationState::of(doc), SegmentationState::of(doc)};
  op.after.region_of_supervertex[3] = RegionId{12345};
  check_rejected(doc, op, "OP-1.3", "supervertex 3");

  op = ReplaceSegmentation{SegmentationState::of(doc), SegmentationState::of(doc)};
  op.after.regions[0].annotation.label = LabelId{999};
  check_rejected(doc, op, "OP-1.4", "unknown label");
}

TEST_CASE_FIXTURE(Fixture, "OP-2: AssignSupervertices rejects out-of-range, repeated, stale and unknown targets") {
  check_rejected(doc, AssignSupervertices{{16}, {region(0)}, {region(1)}}, "OP-2.2",
                 "supervertex 16 is out of range (the document has 16)");
  check_rejected(doc, AssignSupervertices{{0, 0}, {doc.region_of(0), doc.region_of(0)}, {region(1), region(1)}}, "OP-2.1",
                 "listed twice");
  const RegionId elsewhere = doc.region_of(0) == region(3) ? region(4) : region(3);
  check_rejected(doc, AssignSupervertices{{0}, {elsewhere}, {region(1)}}, "OP-2.3", "supervertex 0 is in");
  check_rejected(doc, AssignSupervertices{{0}, {doc.region_of(0)}, {RegionId{42}}}, "OP-2.4", "unknown target");
  check_rejected(doc, AssignSupervertices{{0}, {}, {}}, "OP-2.1", "differ in length");
}

TEST_CASE_FIXTURE(Fixture, "OP-3/OP-4: regions are created fresh and deleted only when empty and as recorded") {
  check_rejected(doc, CreateRegion{{region(0), {}}}, "OP-3.1", "exists");
  check_rejected(doc, CreateRegion{{RegionId::none, {}}}, "OP-3.1", "region id 0");
  check_rejected(doc, CreateRegion{{RegionId{5}, {LabelId{404}, ""}}}, "OP-3.2", "unknown label");
  check_rejected(doc, DeleteRegion{{RegionId{5}, {}}}, "OP-4.1", "unknown region");
  check_rejected(doc, DeleteRegion{{region(0), {}}}, "OP-4.2", "still holds 2 supervertices");
}

TEST_CASE_FIXTURE(Fixture, "OP-5/OP-6: region annotations check the region, the before-state and the label") {
  check_rejected(doc, SetRegionLabel{RegionId{5}, LabelId::none, label(0)}, "OP-5.1", "unknown region");
  check_rejected(doc, SetRegionLabel{region(0), label(1), label(0)}, "OP-5.2", "another label");
  check_rejected(doc, SetRegionLabel{region(0), LabelId::none, LabelId{31337}}, "OP-5.3", "unknown label");
  check_rejected(doc, SetRegionNote{RegionId{5}, "", "x"}, "OP-6.1", "unknown region");
  check_rejected(doc, SetRegionNote{region(0), "old", "x"}, "OP-6.2", "another note");
}

TEST_CASE_FIXTURE(Fixture, "OP-7 … OP-11: the label set keeps ids and names unique and class ids in range") {
  const Label chair = *doc.label_by_name("chair");
  check_rejected(doc, CreateLabel{Label{chair.id, "new", {}, {}, {}}}, "OP-7.1", "exists");
  check_rejected(doc, CreateLabel{Label{LabelId{8}, "", {}, {}, {}}}, "OP-7.2", "name is empty");
  check_rejected(doc, CreateLabel{Label{LabelId{8}, "x", {}, 41, {}}}, "OP-7.2", "NYU40 id 41");
  check_rejected(doc, CreateLabel{Label{LabelId{8}, "chair", {}, {}, {}}}, "OP-7.3", "\"chair\" exists");
  check_rejected(doc, DeleteLabel{Label{LabelId{8}, "x", {}, {}, {}}}, "OP-8.1", "unknown label");
  Label altered = chair;
  altered.color = {0, 0, 0};
  check_rejected(doc, DeleteLabel{altered}, "OP-8.2", "differs");
  check_rejected(doc, RenameLabel{chair.id, "seat", "stool"}, "OP-9.2", "not \"seat\"");
  check_rejected(doc, RenameLabel{chair.id, "chair", "table"}, "OP-9.3", "\"table\" exists");
  check_rejected(doc, RenameLabel{chair.id, "chair", ""}, "OP-9.3", "empty");
  check_rejected(doc, RecolorLabel{LabelId{8}, {}, {}}, "OP-10.1", "unknown label");
  check_rejected(doc, RecolorLabel{chair.id, {9, 9, 9}, {}}, "OP-10.2", "another colour");
  check_rejected(doc, SetLabelClasses{chair.id, 4, 4, {}, {}}, "OP-11.2", "other class ids");
  check_rejected(doc, SetLabelClasses{chair.id, chair.nyu40_id, -3, chair.scannet_id, 1}, "OP-11.3", "NYU40 id -3");
}

TEST_CASE("OP-8.3: a label still in use cannot be deleted") {
  auto h = testing::ops_fixture();
  const Label chair = *h.current().label_by_name("chair");
  auto labelled = h.edit(testing::meta("Label"), [&](ChangeBuilder& b) -> Status {
    return b.set_region_label(b.document().region_ids_sorted()[0], chair.id);
  });
  REQUIRE(labelled);
  check_rejected(h.current(), DeleteLabel{chair}, "OP-8.3", "still used by region");
}

TEST_CASE_FIXTURE(Fixture, "OP-12/OP-13: frames are added within range and removed as recorded, without a mask") {
  Frame f = testing::test_frame();
  f.id = FrameId{1234};
  check_rejected(doc, AddFrame{3, f}, "OP-12.1", "frame position 3 is beyond the 2 frames");
  Frame dup = frame(0);
  check_rejected(doc, AddFrame{0, dup}, "OP-12.2", "exists");
  Frame bad = f;
  bad.intrinsics.fx = -1;
  check_rejected(doc, AddFrame{0, bad}, "OP-12.3", "focal lengths");
  bad = f;
  bad.camera_to_world(0, 1) = 0.5;
  check_rejected(doc, AddFrame{0, bad}, "OP-12.3", "not a rigid transform");
  check_rejected(doc, RemoveFrame{2, frame(1)}, "OP-13.1", "beyond");
  check_rejected(doc, RemoveFrame{0, frame(1)}, "OP-13.2", "as recorded");
  check_rejected(doc, RemoveFrame{0, frame(0)}, "OP-13.3", "still has a mask");
}

TEST_CASE_FIXTURE(Fixture, "OP-14/OP-15: masks must fit their frame and edits must match the recorded tiles") {
  const FrameId f0 = frame(0).id, f1 = frame(1).id;
  check_rejected(doc, SetMask{FrameId{5}, std::nullopt, Mask::filled(64, 48)}, "OP-14.1", "unknown frame");
  check_rejected(doc, SetMask{f1, std::nullopt, Mask::filled(63, 48)}, "OP-14.3", "mask is 63×48 but frame");
  check_rejected(doc, SetMask{f0, std::nullopt, std::nullopt}, "OP-14.2", "not the one recorded");
  const auto tile = MaskTile::uniform(RegionId{7});
  check_rejected(doc, PaintMask{f1, {{0, tile, tile}}}, "OP-15.1", "has no mask");
  check_rejected(doc, PaintMask{f0, {{6, doc.mask(f0)->tile(0), tile}}}, "OP-15.2", "tile 6 is out of range");
  check_rejected(doc, PaintMask{f0, {{0, tile, tile}}}, "OP-15.4", "differs from the record");
  check_rejected(doc, PaintMask{f0, {{0, doc.mask(f0)->tile(0), tile}, {0, doc.mask(f0)->tile(0), tile}}}, "OP-15.2",
                 "edited twice");
}

TEST_CASE_FIXTURE(Fixture, "OP-16: metadata needs a key and the recorded before-value") {
  check_rejected(doc, SetMetadata{"", std::nullopt, "x"}, "OP-16.1", "key is empty");
  check_rejected(doc, SetMetadata{"scene", "other", "x"}, "OP-16.2", "\"scene\" differs");
}
