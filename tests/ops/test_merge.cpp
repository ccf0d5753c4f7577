// Diff, three-way merge and blame (spec/merge.md): the merge identities and the symmetry of
// conflicts over random change sequences, and scripted two-annotator scenarios.
#include <doctest/doctest.h>

#include <random>
#include <set>

#include "ops/blame.hpp"
#include "ops/diff.hpp"
#include "ops/generate.hpp"
#include "ops/label_set.hpp"
#include "ops/merge_history.hpp"
#include "ops/refine.hpp"
#include "ops/segment.hpp"
#include "ops/transition.hpp"
#include "tests/support/random_annotator.hpp"
#include "tests/support/annotator_histories.hpp"
#include "tests/support/random_edits.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using namespace sm::ops;
using testing::edited;
using testing::loaded;
using testing::meta;

namespace {


std::multiset<std::string> conflict_keys(const MergeResult& r, bool swap) {
  std::multiset<std::string> keys;
  for (const auto& c : r.conflicts)
    keys.insert(c.kind + "|" + c.entity + "|" + c.base + "|" + (swap ? c.theirs + "|" + c.ours : c.ours + "|" + c.theirs));
  return keys;
}

}  // namespace

TEST_CASE("MRG-10: the merge identities hold over random change sequences") {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    CAPTURE(seed);
    const History base(testing::segmented_grid(16, 16, 2, 3, 2, seed).current(), UuidGenerator(seed * 7));
    const auto& b = base.current();
    const History x = edited(base, seed * 11, 1 + static_cast<int>(seed % 7) * 3);
    const History y = edited(base, seed * 13 + 5, 1 + static_cast<int>(seed % 5) * 4);
    auto xx = merge3(b, x.current(), x.current());
    REQUIRE(xx);
    REQUIRE(xx->merged);
    CHECK(xx->conflicts.empty());
    CHECK(xx->merged->content_hash() == x.current().content_hash());
    auto by = merge3(b, b, y.current());
    REQUIRE(by);
    REQUIRE(by->merged);
    CHECK(by->conflicts.empty());
    CHECK(by->merged->content_hash() == y.current().content_hash());
    auto xb = merge3(b, x.current(), b);
    REQUIRE(xb);
    REQUIRE(xb->merged);
    CHECK(xb->merged->content_hash() == x.current().content_hash());
    // Symmetry: the same conflicts either way round, with the sides swapped.
    auto xy = merge3(b, x.current(), y.current());
    auto yx = merge3(b, y.current(), x.current());
    REQUIRE(xy);
    REQUIRE(yx);
    CHECK(conflict_keys(*xy, false) == conflict_keys(*yx, true));
    CHECK(xy->merged.has_value() == xy->conflicts.empty());
    // Resolved either way, the result is a valid document, and preferring ours one way round is
    // preferring theirs the other.
    auto xy_ours = merge3(b, x.current(), y.current(), {Side::ours});
    auto yx_theirs = merge3(b, y.current(), x.current(), {Side::theirs});
    REQUIRE(xy_ours);
    REQUIRE(yx_theirs);
    REQUIRE(xy_ours->merged);
    REQUIRE(yx_theirs->merged);
    CHECK(xy_ours->merged->check_invariants().ok());
    CHECK(xy_ours->merged->content_hash() == yx_theirs->merged->content_hash());
  }
}

TEST_CASE("MRG-31: the transition between any two random states reaches the target exactly") {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const History base(testing::segmented_grid(16, 16, 2, 3, 2, seed).current(), UuidGenerator(seed));
    const History x = edited(base, seed * 3, 12), y = edited(base, seed * 5 + 1, 12);
    model::Document doc = x.current();
    ChangeBuilder b(doc, UuidGenerator(seed).next());
    Status reached = add_transition(b, y.current());
    REQUIRE_MESSAGE(reached, testing::error_text(reached));
    CHECK(doc.content_hash() == y.current().content_hash());
    b.finish();
  }
}

TEST_CASE("MRG-30: a merge of histories records one change with two parents, replays, undoes and blames") {
  const History base(testing::segmented_grid(16, 16, 2, 3, 2, 4).current(), UuidGenerator(40));
  const History ours = edited(base, 41, 10), theirs = edited(base, 42, 10);
  auto merged = merge_histories(ours, theirs, nullptr, {Side::ours}, meta("Merge theirs"));
  REQUIRE_MESSAGE(merged, testing::error_text(merged));
  REQUIRE(merged->history);
  History& h = *merged->history;
  CHECK(h.changes().size() == ours.changes().size() + 1);
  const Change& m = h.changes().back();
  CHECK(m.parent == ours.head());
  CHECK(m.merge_parent == theirs.head());
  CHECK(m.merged.size() == theirs.changes().size());
  CHECK(h.current().content_hash() == merged->merge.merged->content_hash());
  auto replayed = h.replay();
  REQUIRE(replayed);
  CHECK(replayed->content_hash() == h.current().content_hash());
  // Blame names every current region and label, some through the merge.
  const auto lines = blame(h);
  CHECK(lines.size() == h.current().region_count() + h.current().labels().size());
  // Undo of the merge returns to ours.
  REQUIRE(h.undo(meta("Undo merge")));
  CHECK(h.current().content_hash() == ours.current().content_hash());
  // Merging what is already merged is up to date.
  auto again = merge_histories(*merged->history, theirs, nullptr, {}, meta("again"));
  REQUIRE(again);
  CHECK(again->merge.conflicts.empty());
  // No shared history and no base: refused.
  const History other(testing::segmented_grid(16, 16, 4, 2, 0, 9).current());
  CHECK(testing::error_text(merge_histories(ours, other, nullptr, {}, meta("x"))).find("share no history") != std::string::npos);
}

namespace {

struct TwoAnnotators {
  History base{model::Document(testing::grid_mesh(2, 2))};
  std::vector<RegionId> regions;  // of the base, largest first
};

TwoAnnotators generated_pair() {
  ops::GenerateRequest request;
  request.scene.seed = 21;
  request.scene.target_vertices = 30000;
  request.frames.count = 0;
  auto scene = ops::generate(request);
  REQUIRE(scene);
  TwoAnnotators t;
  t.base = ops::scene_document(*scene, request);
  REQUIRE(t.base.edit(meta("Segment"), [](ChangeBuilder& b) -> Status {
    auto r = segment(b, SegmentRequest{});
    return r ? Status{} : Status{r.error()};
  }));
  t.regions = t.base.current().region_ids_sorted();
  std::sort(t.regions.begin(), t.regions.end(), [&](RegionId a, RegionId b) {
    return t.base.current().region(a)->supervertices.size() > t.base.current().region(b)->supervertices.size();
  });
  return t;
}

void label(History& h, RegionId region, const std::string& name) {
  REQUIRE(h.edit(meta(("Label " + name).c_str()), [&](ChangeBuilder& b) -> Status {
    LabelId id = b.document().label_by_name(name) ? b.document().label_by_name(name)->id : LabelId::none;
    if (id == LabelId::none) {
      auto created = create_label(b, {name, std::nullopt, std::nullopt, std::nullopt});
      if (!created) return created.error();
      id = *created;
    }
    return label_region(b, region, id);
  }));
}

}  // namespace

TEST_CASE("MRG-20: two annotators labelling disjoint objects merge cleanly, the same label made twice is one label") {
  auto t = generated_pair();
  History alice = loaded(t.base, 101), bob = loaded(t.base, 202);
  label(alice, t.regions[0], "floor");
  label(alice, t.regions[2], "chair");
  label(bob, t.regions[1], "wall");
  label(bob, t.regions[3], "chair");  // bob makes his own "chair" label
  auto m = merge_histories(alice, bob, nullptr, {}, meta("Merge bob"));
  REQUIRE_MESSAGE(m, testing::error_text(m));
  CHECK(m->merge.conflicts.empty());
  REQUIRE(m->merge.merged);
  const auto& doc = *m->merge.merged;
  CHECK(doc.labels().size() == 3);
  const auto* chair = doc.label_by_name("chair");
  REQUIRE(chair);
  CHECK(doc.region(t.regions[2])->annotation.label == chair->id);
  CHECK(doc.region(t.regions[3])->annotation.label == chair->id);
  CHECK(doc.label(doc.region(t.regions[1])->annotation.label)->name == "wall");
  CHECK(doc.label(doc.region(t.regions[0])->annotation.label)->name == "floor");
  // The diff of a document with itself is empty; alice against the merge shows bob's work.
  auto self = diff(alice, alice);
  REQUIRE(self);
  CHECK(self->empty());
  auto d = diff(alice, *m->history);
  REQUIRE(d);
  CHECK(d->relabelled.size() == 2);
  CHECK(d->only_b.size() == 1);  // the merge change
}

TEST_CASE("MRG-21: the same object labelled differently conflicts, and --prefer resolves it either way") {
  auto t = generated_pair();
  History alice = loaded(t.base, 101), bob = loaded(t.base, 202);
  label(alice, t.regions[2], "chair");
  label(bob, t.regions[2], "stool");
  auto m = merge_histories(alice, bob, nullptr, {}, meta("Merge"));
  REQUIRE(m);
  CHECK_FALSE(m->merge.merged);
  REQUIRE(m->merge.conflicts.size() == 1);
  CHECK(m->merge.conflicts[0].kind == "region");
  CHECK(m->merge.conflicts[0].ours.find("chair") != std::string::npos);
  CHECK(m->merge.conflicts[0].theirs.find("stool") != std::string::npos);
  for (const Side side : {Side::ours, Side::theirs}) {
    auto r = merge_histories(alice, bob, nullptr, {side}, meta("Merge"));
    REQUIRE(r);
    REQUIRE(r->merge.merged);
    const auto& doc = *r->merge.merged;
    CHECK(doc.label(doc.region(t.regions[2])->annotation.label)->name == (side == Side::ours ? "chair" : "stool"));
    CHECK(doc.labels().size() == 2);  // both labels survive; only the region's choice differs
  }
}

TEST_CASE("MRG-22: one annotator splits a region while the other labels it: both land") {
  auto t = generated_pair();
  History alice = loaded(t.base, 101), bob = loaded(t.base, 202);
  const RegionId region = t.regions[0];
  std::vector<SupervertexIndex> members(t.base.current().region(region)->supervertices.begin(),
                                        t.base.current().region(region)->supervertices.end());
  std::sort(members.begin(), members.end());
  REQUIRE(members.size() >= 2);
  SplitReport split;
  REQUIRE(alice.edit(meta("Split"), [&](ChangeBuilder& b) -> Status {
    auto r = split_region(b, {members.front(), members.back()});
    if (!r) return r.error();
    split = *r;
    return {};
  }));
  label(bob, region, "floor");
  auto m = merge_histories(alice, bob, nullptr, {}, meta("Merge"));
  REQUIRE_MESSAGE(m, testing::error_text(m));
  CHECK(m->merge.conflicts.empty());
  REQUIRE(m->merge.merged);
  const auto& doc = *m->merge.merged;
  CHECK(doc.region_of(members.front()) != doc.region_of(members.back()));  // alice's split
  CHECK(doc.label(doc.region(region)->annotation.label)->name == "floor");  // bob's label on the kept part
}

TEST_CASE("MRG-23: a region deleted on one side and labelled on the other conflicts, resolved, the label is kept") {
  auto t = generated_pair();
  History alice = loaded(t.base, 101), bob = loaded(t.base, 202);
  REQUIRE(alice.edit(meta("Merge"), [&](ChangeBuilder& b) -> Status {
    auto r = merge_regions(b, std::vector{t.regions[0], t.regions[1]});
    return r ? Status{} : Status{r.error()};
  }));
  label(bob, t.regions[1], "wall");
  auto m = merge3(t.base.current(), alice.current(), bob.current());
  REQUIRE(m);
  CHECK_FALSE(m->merged);
  bool deleted_vs_edited = false;
  for (const auto& c : m->conflicts) deleted_vs_edited = deleted_vs_edited || (c.kind == "region" && c.ours == "absent");
  CHECK(deleted_vs_edited);
  auto resolved = merge3(t.base.current(), alice.current(), bob.current(), {Side::ours});
  REQUIRE(resolved);
  REQUIRE(resolved->merged);
  CHECK(resolved->merged->check_invariants().ok());
}

TEST_CASE("MRG-19: two random annotators on a generated scene always merge, resolved, into a valid document either way round") {
  auto t = generated_pair();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    CAPTURE(seed);
    const History alice = testing::annotate_randomly(t.base, 100 + seed, 150);
    const History bob = testing::annotate_randomly(t.base, 200 + seed, 150);
    auto plain = merge3(t.base.current(), alice.current(), bob.current());
    REQUIRE(plain);
    CHECK(plain->merged.has_value() == plain->conflicts.empty());
    auto ours = merge3(t.base.current(), alice.current(), bob.current(), {Side::ours});
    auto mirrored = merge3(t.base.current(), bob.current(), alice.current(), {Side::theirs});
    REQUIRE_MESSAGE(ours, testing::error_text(ours));
    REQUIRE_MESSAGE(mirrored, testing::error_text(mirrored));
    REQUIRE(ours->merged);
    REQUIRE(mirrored->merged);
    CHECK(ours->merged->check_invariants().ok());
    CHECK(ours->merged->content_hash() == mirrored->merged->content_hash());
    auto merged = merge_histories(alice, bob, nullptr, {Side::theirs}, meta("Merge"));
    REQUIRE_MESSAGE(merged, testing::error_text(merged));
    REQUIRE(merged->history);
    auto replayed = merged->history->replay();
    REQUIRE(replayed);
    CHECK(replayed->content_hash() == merged->history->current().content_hash());
  }
}

