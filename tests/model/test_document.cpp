#include <doctest/doctest.h>

#include "model/document.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using namespace sm::model;

namespace {
DocumentParts valid_parts() {
  DocumentParts p;
  p.mesh = testing::grid_mesh(8, 8);
  p.segmentation = testing::block_segmentation(8, 8, 4);  // 4 supervertices
  p.regions = {{RegionId{10}, {}}, {RegionId{20}, {LabelId{5}, "note"}}};
  p.region_of_supervertex = {RegionId{10}, RegionId{10}, RegionId{20}, RegionId{20}};
  p.labels = {Label{LabelId{5}, "chair", {1, 2, 3}, 5, std::nullopt}};
  Frame f = testing::test_frame();
  f.id = FrameId{77};
  p.frames = {f};
  p.masks = {{FrameId{77}, Mask::filled(64, 48, RegionId{20})}};
  p.metadata = {{"scene", "test"}};
  return p;
}
}  // namespace

TEST_CASE("a document assembled from valid parts satisfies every invariant") {
  auto doc = Document::assemble(valid_parts());
  REQUIRE(doc);
  CHECK(doc->check_invariants().ok());
  CHECK(doc->supervertex_count() == 4);
  CHECK(doc->region(RegionId{20})->vertex_count == 32);
  CHECK(doc->vertices_of(RegionId{10}).size() == 32);
  CHECK(doc->region_of_vertex(63) == RegionId{20});
  CHECK(doc->label_by_name("chair")->id == LabelId{5});
}

TEST_CASE("INV-5: assembly rejects a supervertex assigned to an unknown region") {
  auto p = valid_parts();
  p.region_of_supervertex[3] = RegionId{99};
  auto doc = Document::assemble(std::move(p));
  REQUIRE_FALSE(doc);
  CHECK(doc.error().context == "INV-5");
  CHECK(doc.error().message.find("supervertex 3") != std::string::npos);
}

TEST_CASE("INV-3: assembly rejects a segmentation of another mesh") {
  auto p = valid_parts();
  p.segmentation = testing::block_segmentation(4, 4, 2);
  CHECK_FALSE(Document::assemble(std::move(p)));
}

TEST_CASE("INV-7: label names are unique") {
  auto p = valid_parts();
  p.labels.push_back(Label{LabelId{6}, "chair", {0, 0, 0}, std::nullopt, std::nullopt});
  auto doc = Document::assemble(std::move(p));
  REQUIRE_FALSE(doc);
  CHECK(doc.error().context == "INV-7");
}

TEST_CASE("INV-8: a region may only carry an existing label") {
  auto p = valid_parts();
  p.regions[1].annotation.label = LabelId{6};
  auto doc = Document::assemble(std::move(p));
  REQUIRE_FALSE(doc);
  CHECK(doc.error().context == "INV-8");
}

TEST_CASE("INV-9: a frame pose must be rigid") {
  auto p = valid_parts();
  p.frames[0].camera_to_world(0, 0) = 2.0;
  auto doc = Document::assemble(std::move(p));
  REQUIRE_FALSE(doc);
  CHECK(doc.error().context == "INV-9");
}

TEST_CASE("INV-10: a mask must have its frame's size") {
  auto p = valid_parts();
  p.masks[0].second = Mask::filled(32, 32);
  auto doc = Document::assemble(std::move(p));
  REQUIRE_FALSE(doc);
  CHECK(doc.error().context == "INV-10");
}

TEST_CASE("the content hash is canonical: same state, same hash, any change, another hash") {
  auto a = Document::assemble(valid_parts());
  auto p = valid_parts();
  std::swap(p.regions[0], p.regions[1]);  // order of regions is not part of the state
  auto b = Document::assemble(std::move(p));
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->content_hash() == b->content_hash());
  auto q = valid_parts();
  q.regions[0].annotation.note = "x";
  auto c = Document::assemble(std::move(q));
  CHECK(c->content_hash() != a->content_hash());
}

TEST_CASE("to_parts and assemble round-trip a document") {
  auto a = Document::assemble(valid_parts());
  auto b = Document::assemble(a->to_parts());
  REQUIRE(b);
  CHECK(b->content_hash() == a->content_hash());
}
