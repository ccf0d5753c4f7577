// Undo, redo, coalescing, checkpoints and replay (spec/history.md).
#include "tests/ops/fixture.hpp"

using namespace sm;
using namespace sm::ops;
using namespace sm::model;

namespace {
Result<const Change*> note(History& h, const char* text, const char* gesture = "") {
  return h.edit(testing::meta(text, gesture), [&](ChangeBuilder& b) -> Status {
    return b.set_region_note(b.document().region_ids_sorted()[0], text);
  });
}
std::string first_note(const History& h) {
  return h.current().region(h.current().region_ids_sorted()[0])->annotation.note;
}
}  // namespace

TEST_CASE("HIST-1: undo appends the inverse change, marked as undoing its target") {
  auto h = testing::ops_fixture();
  REQUIRE(note(h, "a"));
  const Uuid target = h.head();
  const auto version = h.version();
  auto undone = h.undo(testing::meta(""));
  REQUIRE(undone);
  CHECK(h.version() == version + 1);
  CHECK((*undone)->undoes == std::vector<Uuid>{target});
  CHECK((*undone)->title == "Undo a");
  CHECK(first_note(h) == "");
}

TEST_CASE("HIST-2: redo undoes the undo, a new change clears redo") {
  auto h = testing::ops_fixture();
  REQUIRE(note(h, "a"));
  REQUIRE(note(h, "b"));
  REQUIRE(h.undo(testing::meta("")));
  REQUIRE(h.undo(testing::meta("")));
  CHECK(first_note(h) == "");
  CHECK(h.can_redo());
  auto redone = h.redo(testing::meta(""));
  REQUIRE(redone);
  CHECK((*redone)->title == "a");
  CHECK(first_note(h) == "a");
  REQUIRE(note(h, "c"));
  CHECK_FALSE(h.can_redo());
  CHECK_FALSE(h.redo(testing::meta("")));
  REQUIRE(h.undo(testing::meta("")));
  CHECK(first_note(h) == "a");
}

TEST_CASE("HIST-3: undoing a redo is undo again, and the undo stack walks back to the start") {
  auto h = testing::ops_fixture();
  const auto start = h.current().content_hash();
  const auto changes_at_start = h.version();
  REQUIRE(note(h, "a"));
  REQUIRE(h.undo(testing::meta("")));
  REQUIRE(h.redo(testing::meta("")));
  REQUIRE(h.undo(testing::meta("")));
  CHECK(first_note(h) == "");
  REQUIRE(h.redo(testing::meta("")));
  CHECK(first_note(h) == "a");
  while (h.can_undo()) REQUIRE(h.undo(testing::meta("")));
  CHECK(h.current().content_hash() == h.base().content_hash());
  CHECK(h.version() > changes_at_start);
  (void)start;
}

TEST_CASE("HIST-4: consecutive changes with one gesture key undo as one step") {
  auto h = testing::ops_fixture();
  REQUIRE(note(h, "before"));
  REQUIRE(note(h, "s1", "stroke"));
  REQUIRE(note(h, "s2", "stroke"));
  REQUIRE(note(h, "s3", "stroke"));
  auto undone = h.undo(testing::meta(""));
  REQUIRE(undone);
  CHECK((*undone)->undoes.size() == 3);
  CHECK(first_note(h) == "before");
  REQUIRE(h.redo(testing::meta("")));
  CHECK(first_note(h) == "s3");
}

TEST_CASE("HIST-4: a gesture interrupted by another change starts a new step") {
  auto h = testing::ops_fixture();
  REQUIRE(note(h, "s1", "stroke"));
  REQUIRE(note(h, "x"));
  REQUIRE(note(h, "s2", "stroke"));
  REQUIRE(h.undo(testing::meta("")));
  CHECK(first_note(h) == "x");
}

TEST_CASE("HIST-5: a committed change must follow the head") {
  auto h = testing::ops_fixture();
  Change c;
  c.id = UuidGenerator(1234).next();
  c.parent = Uuid{1, 2};
  c.ops.push_back(SetMetadata{"k", std::nullopt, "v"});
  auto r = h.commit(c);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == ErrorCode::conflict);
  c.parent = h.head();
  CHECK(h.commit(c));
  // The same id again is refused, naming it; so is a nil id.
  c.parent = h.head();
  auto again = h.commit(c);
  REQUIRE_FALSE(again);
  CHECK(again.error().code == ErrorCode::already_exists);
  CHECK(again.error().what().find(c.id.to_string()) != std::string::npos);
  c.id = Uuid{};
  auto nil = h.commit(c);
  REQUIRE_FALSE(nil);
  CHECK(nil.error().code == ErrorCode::invalid_argument);
}

TEST_CASE("HIST-2: redo's title is made from data: the undone change's title, whatever the undo was called") {
  auto h = testing::ops_fixture();
  REQUIRE(note(h, "Undo the damage"));  // a title that happens to start with "Undo "
  REQUIRE(note(h, "b"));
  REQUIRE(h.undo(testing::meta("oops")));  // an undo given its own title
  CHECK(h.redo_title() == "b");
  auto redone = h.redo(testing::meta(""));
  REQUIRE(redone);
  CHECK((*redone)->title == "b");
  REQUIRE(h.undo(testing::meta("")));
  REQUIRE(h.undo(testing::meta("")));
  CHECK(h.changes().back().title == "Undo Undo the damage");
  CHECK(h.redo_title() == "Undo the damage");
  // Redo of a redo's undo: still the original change's name.
  REQUIRE(h.redo(testing::meta("")));
  REQUIRE(h.undo(testing::meta("")));
  CHECK(h.redo_title() == "Undo the damage");
}

TEST_CASE("HIST-6: a checkpoint waits for N changes and for the changes to outweigh the copy") {
  // Interval 4; each change is a few bytes, the document's own state far more: no checkpoint
  // after 4 changes, one only once the changes' bytes reach the copy's.
  History h(testing::segmented_grid(16, 16, 2, 2).current(), UuidGenerator(3), 4);
  const std::size_t state = h.current().mutable_state_bytes();
  std::size_t changes_bytes = 0;
  int i = 0;
  for (; h.checkpoint_count() == 0 && i < 10000; ++i) {
    REQUIRE(h.edit(testing::meta("n"), [&](ChangeBuilder& b) -> Status { return b.set_metadata("i", std::to_string(i)); }));
    changes_bytes += ops::memory_bytes(h.changes().back());
    if (h.checkpoint_count() == 0) CHECK((i + 1 < 4 || changes_bytes < state));
  }
  CHECK(h.checkpoint_count() == 1);
  CHECK(i >= 4);
  CHECK(changes_bytes >= state);
  CHECK(History::kDefaultCheckpointInterval == 64);
}

TEST_CASE("HIST-6 HIST-9: state_at seeks through checkpoints to the same state replay gives") {
  History h(testing::segmented_grid(8, 8, 2, 2).current(), UuidGenerator(3), 4);
  std::vector<std::uint64_t> hashes{h.current().content_hash()};
  for (int i = 0; i < 30; ++i) {
    REQUIRE(h.edit(testing::meta("n"), [&](ChangeBuilder& b) -> Status {
      return b.set_metadata("i", std::string(400, 'x') + std::to_string(i));
    }));
    hashes.push_back(h.current().content_hash());
  }
  CHECK(h.checkpoint_count() >= 1);
  for (std::size_t v = 0; v <= 30; ++v) {
    auto s = h.state_at(v);
    REQUIRE(s);
    CHECK(s->content_hash() == hashes[v]);
  }
  CHECK_FALSE(h.state_at(31));
  auto r = h.replay();
  REQUIRE(r);
  CHECK(r->content_hash() == h.current().content_hash());
}

TEST_CASE("HIST-7 HIST-10: a history replayed from its changes has the same state and undo stacks") {
  auto h = testing::ops_fixture();
  REQUIRE(note(h, "a"));
  REQUIRE(note(h, "s1", "g"));
  REQUIRE(note(h, "s2", "g"));
  REQUIRE(h.undo(testing::meta("")));
  auto copy = History::replayed(h.base(), h.changes());
  REQUIRE(copy);
  CHECK(copy->current().content_hash() == h.current().content_hash());
  CHECK(copy->undo_title() == h.undo_title());
  CHECK(copy->redo_title() == h.redo_title());
  REQUIRE(copy->redo(testing::meta("")));
  CHECK(first_note(*copy) == "s2");
}

TEST_CASE("HIST-10: replaying a change list with a broken change names it") {
  auto h = testing::ops_fixture();
  REQUIRE(note(h, "a"));
  auto changes = h.changes();
  std::get<SetRegionNote>(changes.back().ops[0]).before = "wrong";
  auto copy = History::replayed(h.base(), changes);
  REQUIRE_FALSE(copy);
  CHECK(copy.error().what().find("change 2") != std::string::npos);
}
