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

TEST_CASE("CHG-5: text with a NUL byte is refused, naming the field and the byte, and nothing is recorded") {
  auto h = testing::ops_fixture();
  const std::string nul("ta\0ble", 6);
  const RegionId a = h.current().region_ids_sorted()[0];
  const auto before = h.current().content_hash();
  const std::vector<std::pair<std::string, std::function<Status(ChangeBuilder&)>>> edits = {
      {"label name",
       [&](ChangeBuilder& b) -> Status {
         auto id = b.create_label(nul, {1, 2, 3});
         if (!id) return id.error();
         return {};
       }},
      {"note", [&](ChangeBuilder& b) { return b.set_region_note(a, nul); }},
      {"metadata key", [&](ChangeBuilder& b) { return b.set_metadata(nul, "v"); }},
      {"metadata value", [&](ChangeBuilder& b) { return b.set_metadata("k", nul); }},
  };
  for (const auto& [field, edit] : edits) {
    CAPTURE(field);
    auto r = h.edit(testing::meta("t"), edit);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == ErrorCode::invalid_argument);
    CHECK(r.error().what().find(field + " \"ta\\0…\" holds a NUL byte at byte 2") != std::string::npos);
    CHECK(r.error().what().find("CHG-5") != std::string::npos);
  }
  for (const char* part : {"author", "title", "gesture"}) {
    CAPTURE(part);
    ChangeMeta meta = testing::meta("t");
    (std::string(part) == "author" ? meta.author : std::string(part) == "title" ? meta.title : meta.gesture) = nul;
    auto r = h.edit(meta, [](ChangeBuilder& b) { return b.set_metadata("k", "v"); });
    REQUIRE_FALSE(r);
    CHECK(r.error().what().find(std::string(part) + " \"ta") != std::string::npos);
    Change c;
    c.id = UuidGenerator(99).next();
    c.parent = h.head();
    c.author = meta.author, c.title = meta.title, c.gesture = meta.gesture;
    c.ops.push_back(SetMetadata{"k", std::nullopt, "v"});
    CHECK_FALSE(h.commit(c));  // a recorded change (op log, journal, merge) too
  }
  CHECK(h.current().content_hash() == before);
  CHECK(check_text(std::string("no nul here"), "x"));
}
