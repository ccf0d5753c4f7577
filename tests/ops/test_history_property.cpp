// A seeded generator of valid random changes drives 10,000 changes: replay equals the live
// document, undo/redo walks restore every earlier hash, checkpoints agree with replay.
#include <random>
#include <set>

#include "tests/ops/fixture.hpp"
#include "tests/support/random_edits.hpp"

using namespace sm;
using namespace sm::ops;

TEST_CASE("property: over 10,000 random changes with undo and redo, replay and seeking agree with the live document") {
  History h(testing::segmented_grid(24, 24, 3, 3, 2, 17).current(), UuidGenerator(18), 64);
  testing::RandomEditor editor(19, 24, 24);
  std::mt19937_64 rng(20);
  std::vector<std::uint64_t> hash_at{h.current().content_hash()};
  // For each version, the versions whose state an undo/redo walk must reproduce.
  int undos = 0, redos = 0;
  while (h.version() < 10000) {
    const int dice = static_cast<int>(rng() % 10);
    if (dice == 0 && h.can_undo()) {
      REQUIRE(h.undo(testing::meta("")));
      ++undos;
    } else if (dice == 1 && h.can_redo()) {
      REQUIRE(h.redo(testing::meta("")));
      ++redos;
    } else {
      const char* gesture = dice == 2 ? "stroke" : "";
      auto done = h.edit(testing::meta("random", gesture), [&](ChangeBuilder& b) -> Status {
        editor.edit(b);
        return Status{};
      });
      REQUIRE(done);
    }
    hash_at.resize(h.version() + 1, 0);
    hash_at[h.version()] = h.current().content_hash();
  }
  CHECK(undos > 500);
  CHECK(redos > 100);
  REQUIRE(h.current().check_invariants().ok());

  auto replayed = h.replay();
  REQUIRE(replayed);
  CHECK(replayed->content_hash() == h.current().content_hash());

  // Versions reached by edits that were not recorded one at a time (none here) would be 0.
  for (std::size_t v = 0; v <= h.version(); v += 37) {
    auto s = h.state_at(v);
    REQUIRE(s);
    if (hash_at[v] != 0) CHECK(s->content_hash() == hash_at[v]);
  }

  // Undo everything: every undo lands on the hash of a state the history has been in before.
  std::set<std::uint64_t> known(hash_at.begin(), hash_at.end());
  int steps = 0;
  while (h.can_undo()) {
    REQUIRE(h.undo(testing::meta("")));
    CHECK(known.contains(h.current().content_hash()));
    ++steps;
  }
  CHECK(h.current().content_hash() == h.base().content_hash());
  // And redo as many steps back to the state before the walk (redo steps left over from
  // before the walk lie beneath them).
  const auto top = hash_at.back();
  for (int i = 0; i < steps; ++i) REQUIRE(h.redo(testing::meta("")));
  CHECK(h.current().content_hash() == top);
  CHECK(steps > 0);

  auto reloaded = History::replayed(h.base(), h.changes(), UuidGenerator(1));
  REQUIRE(reloaded);
  CHECK(reloaded->current().content_hash() == h.current().content_hash());
  CHECK(reloaded->can_undo() == h.can_undo());
}
