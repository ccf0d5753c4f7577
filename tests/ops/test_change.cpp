#include "tests/ops/fixture.hpp"

using namespace sm;
using namespace sm::ops;
using namespace sm::model;

TEST_CASE("a change applies all-or-nothing: a failing op reverts the ops before it") {
  auto h = testing::ops_fixture();
  Document doc = h.current();
  const auto before = doc.content_hash();
  const RegionId a = doc.region_ids_sorted()[0];
  Change c;
  c.ops.push_back(SetRegionNote{a, "", "first"});
  c.ops.push_back(SetMetadata{"k", std::nullopt, "v"});
  c.ops.push_back(SetRegionNote{a, "", "again"});  // stale: the note is now "first"
  Status s = apply_change(doc, c);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().what().find("op 2") != std::string::npos);
  CHECK(doc.content_hash() == before);
}

TEST_CASE("the builder fills before-states from the document as earlier ops left it") {
  auto h = testing::ops_fixture();
  const RegionId a = h.current().region_ids_sorted()[0];
  auto done = h.edit(testing::meta("Two notes"), [&](ChangeBuilder& b) -> Status {
    SM_TRY(b.set_region_note(a, "one"));
    return b.set_region_note(a, "two");
  });
  REQUIRE(done);
  REQUIRE(*done != nullptr);
  const auto& ops = (*done)->ops;
  REQUIRE(ops.size() == 2);
  CHECK(std::get<SetRegionNote>(ops[1]).before == "one");
}

TEST_CASE("merging regions moves every supervertex into the target and deletes the sources") {
  auto h = testing::ops_fixture();
  auto ids = h.current().region_ids_sorted();
  auto done = h.edit(testing::meta("Merge 3 regions"), [&](ChangeBuilder& b) -> Status {
    return b.merge_regions(ids[0], std::vector<RegionId>{ids[1], ids[2]});
  });
  REQUIRE(done);
  const Document& doc = h.current();
  CHECK(doc.region_count() == ids.size() - 2);
  CHECK(doc.region(ids[0])->supervertices.size() == 6);
  CHECK(doc.region(ids[0])->vertex_count == 96);
  CHECK_FALSE(doc.has_region(ids[1]));
}

TEST_CASE("extracting supervertices makes a new region and deletes any region it empties") {
  auto h = testing::ops_fixture();
  const Document& doc = h.current();
  const RegionId source = doc.region_of(0);
  const auto members = doc.region(source)->supervertices;
  RegionId made{};
  auto done = h.edit(testing::meta("Extract"), [&](ChangeBuilder& b) -> Status {
    auto id = b.extract(members);
    if (!id) return Status(id.error());
    made = *id;
    return Status{};
  });
  REQUIRE(done);
  CHECK(h.current().has_region(made));
  CHECK_FALSE(h.current().has_region(source));
  CHECK(h.current().region_of(0) == made);
}

TEST_CASE("a failing edit leaves the document and the history untouched") {
  auto h = testing::ops_fixture();
  const auto before = h.current().content_hash();
  const auto version = h.version();
  auto done = h.edit(testing::meta("Bad"), [&](ChangeBuilder& b) -> Status {
    SM_TRY(b.set_metadata("a", "b"));
    return b.assign(std::vector<SupervertexIndex>{99}, h.current().region_ids_sorted()[0]);
  });
  REQUIRE_FALSE(done);
  CHECK(done.error().message.find("supervertex 99 is out of range") != std::string::npos);
  CHECK(h.current().content_hash() == before);
  CHECK(h.version() == version);
}

TEST_CASE("painting a mask records only the tiles the stroke touched") {
  auto h = testing::ops_fixture();
  const FrameId f = h.current().frames()[0].id;
  const RegionId r = h.current().region_ids_sorted()[1];
  std::vector<ChangeBuilder::Pixel> stroke{{1, 1, r}, {2, 1, r}, {40, 40, r}};
  auto done = h.edit(testing::meta("Paint", "stroke-1"), [&](ChangeBuilder& b) -> Status { return b.paint_mask(f, stroke); });
  REQUIRE(done);
  const auto& op = std::get<PaintMask>((*done)->ops.at(0));
  CHECK(op.edits.size() == 2);
  CHECK(h.current().mask(f)->at(40, 40) == r);
  CHECK(h.current().mask(f)->at(41, 40) != r);
}
