// Per-conflict resolution (spec/merge.md MRG-50 … MRG-55), resolutions in the merged history
// (spec/history.md HIST-40, HIST-41), votes of several annotators and their agreement (MRG-60 …
// MRG-73).
#include <doctest/doctest.h>

#include <random>
#include <set>

#include "algorithms/fleiss_kappa.hpp"
#include "ops/agreement.hpp"
#include "ops/merge_history.hpp"
#include "ops/merge_review.hpp"
#include "ops/refine.hpp"
#include "ops/label_set.hpp"
#include "ops/vote.hpp"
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


// A region's annotation by label id (a label's own name may be another conflict's choice).
std::string annotation_id_of(const model::Document& d, RegionId r) {
  const auto* e = d.region(r);
  return e ? std::to_string(raw(e->annotation.label)) + "|" + e->annotation.note : "absent";
}

std::string annotation_of(const model::Document& d, RegionId r) {
  const auto* e = d.region(r);
  if (!e) return "absent";
  const auto* l = d.label(e->annotation.label);
  return (l ? l->name : "-") + "|" + e->annotation.note;
}

RegionId region_in(const std::string& entity) {
  return RegionId{std::stoull(entity.substr(std::string("region ").size()), nullptr, 16)};
}

}  // namespace

TEST_CASE("MRG-51: a per-conflict resolution equals the --prefer run on the conflicts chosen alike") {
  std::size_t checked = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    CAPTURE(seed);
    const History base(testing::segmented_grid(16, 16, 2, 3, 2, seed).current(), UuidGenerator(seed * 7));
    const auto& b = base.current();
    const History x = edited(base, seed * 11, 6 + static_cast<int>(seed % 5) * 3);
    const History y = edited(base, seed * 13 + 5, 6 + static_cast<int>(seed % 4) * 4);
    auto listed = merge3(b, x.current(), y.current());
    REQUIRE(listed);
    if (listed->conflicts.empty()) continue;
    auto po = merge3(b, x.current(), y.current(), {Side::ours});
    auto pt = merge3(b, x.current(), y.current(), {Side::theirs});
    REQUIRE(po);
    REQUIRE(pt);
    // Every conflict chosen ours one by one: exactly --prefer ours.
    MergeOptions all_ours;
    for (const auto& c : listed->conflicts) all_ours.choices[c.id] = Choice::ours;
    auto same = merge3(b, x.current(), y.current(), all_ours);
    REQUIRE_MESSAGE(same, testing::error_text(same));
    REQUIRE(same->merged);
    CHECK(same->merged->content_hash() == po->merged->content_hash());
    // Mixed, by the 8-digit ids the list prints: each conflict as the prefer run of its side.
    std::mt19937_64 rng(seed);
    MergeOptions mixed;
    std::map<std::string, Choice> chosen;
    for (const auto& c : listed->conflicts) {
      const Choice side = rng() % 2 ? Choice::ours : Choice::theirs;
      chosen[c.id] = side;
      mixed.choices[short_conflict_id(listed->conflicts, c.id)] = side;
    }
    auto m = merge3(b, x.current(), y.current(), mixed);
    REQUIRE_MESSAGE(m, testing::error_text(m));
    if (!m->merged) {
      // A choice can leave a reference to something the other choice dropped (MRG-18): a new
      // conflict, listed as unresolved; every listed one is resolved.
      for (const auto& c : m->conflicts)
        if (!c.choice) CHECK(c.kind != "supervertex");
      continue;
    }
    const auto& doc = *m->merged;
    std::set<std::uint32_t> in_conflict;
    for (const auto& c : listed->conflicts) {
      if (!chosen.contains(c.id)) continue;
      const auto& prefer_doc = *(chosen[c.id] == Choice::ours ? po : pt)->merged;
      if (c.kind == "supervertex") {
        for (const auto s : c.elements) {
          in_conflict.insert(s);
          CHECK(doc.region_of(static_cast<model::SupervertexIndex>(s)) ==
                prefer_doc.region_of(static_cast<model::SupervertexIndex>(s)));
        }
        ++checked;
      }
      if (c.kind == "region" && c.base.find("still assigned") == std::string::npos) {
        CHECK(annotation_id_of(doc, region_in(c.entity)) == annotation_id_of(prefer_doc, region_in(c.entity)));
        ++checked;
      }
    }
    // Everything outside the conflicts is what both prefer runs agree on.
    for (std::size_t s = 0; s < doc.supervertex_count(); ++s) {
      if (in_conflict.contains(static_cast<std::uint32_t>(s))) continue;
      const auto sv = static_cast<model::SupervertexIndex>(s);
      CHECK(doc.region_of(sv) == po->merged->region_of(sv));
    }
  }
  CHECK(checked >= 8);
}

TEST_CASE("MRG-50: conflict ids are stable across runs and tell conflicts apart") {
  const History base(testing::segmented_grid(16, 16, 2, 3, 2, 3).current(), UuidGenerator(21));
  const History x = edited(base, 33, 20), y = edited(base, 44, 20);
  auto a = merge3(base.current(), x.current(), y.current());
  auto b = merge3(base.current(), x.current(), y.current());
  REQUIRE(a);
  REQUIRE(b);
  REQUIRE_FALSE(a->conflicts.empty());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < a->conflicts.size(); ++i) {
    CHECK(a->conflicts[i].id == b->conflicts[i].id);
    CHECK(a->conflicts[i].id.size() == 16);
    ids.insert(a->conflicts[i].id);
  }
  CHECK(ids.size() == a->conflicts.size());
  CHECK(a->unresolved == a->conflicts.size());
  // An id that names no conflict is reported back, not guessed at (MRG-53).
  MergeOptions typo;
  typo.choices["ffff0000"] = Choice::ours;
  auto t = merge3(base.current(), x.current(), y.current(), typo);
  REQUIRE(t);
  CHECK(t->unmatched_choices == std::vector<std::string>{"ffff0000"});
}

namespace {

struct Labelled {
  History base;
  RegionId floor;
};

Labelled labelled_base() {
  History h(testing::segmented_grid(16, 16, 2, 4, 0, 5).current(), UuidGenerator(5));
  const RegionId r = h.current().region_ids_sorted().front();
  return {std::move(h), r};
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

TEST_CASE("MRG-52: base is a choice where the base holds a value, and refused where it holds none") {
  auto t = labelled_base();
  History alice = loaded(t.base, 1), bob = loaded(t.base, 2);
  label(alice, t.floor, "floor");
  label(bob, t.floor, "ground");
  auto listed = merge3(t.base.current(), alice.current(), bob.current());
  REQUIRE(listed);
  REQUIRE(listed->conflicts.size() == 1);
  MergeOptions base_choice;
  base_choice.choices[listed->conflicts[0].id.substr(0, 6)] = Choice::base;
  auto m = merge3(t.base.current(), alice.current(), bob.current(), base_choice);
  REQUIRE_MESSAGE(m, testing::error_text(m));
  REQUIRE(m->merged);
  CHECK(annotation_of(*m->merged, t.floor) == annotation_of(t.base.current(), t.floor));
  // Two labels named alike, made apart: the base has neither, so base is no choice.
  History carol = loaded(t.base, 3), dave = loaded(t.base, 4);
  for (const auto& entry : {std::pair(&carol, model::Rgb8{1, 2, 3}), std::pair(&dave, model::Rgb8{9, 9, 9})}) {
    const model::Rgb8 colour = entry.second;
    REQUIRE(entry.first->edit(meta("stool"), [&](ChangeBuilder& b) -> Status {
      auto made = b.create_label("stool", colour);
      return made ? Status{} : Status{made.error()};
    }));
  }
  auto names = merge3(t.base.current(), carol.current(), dave.current());
  REQUIRE(names);
  REQUIRE(names->conflicts.size() == 1);
  CHECK(names->conflicts[0].kind == "label name");
  MergeOptions refused;
  refused.choices[names->conflicts[0].id] = Choice::base;
  CHECK(testing::error_text(merge3(t.base.current(), carol.current(), dave.current(), refused)).find("base is not a choice") !=
        std::string::npos);
  // Chosen theirs: dave's label keeps the name, carol's is renamed (MRG-15).
  MergeOptions theirs;
  theirs.choices[names->conflicts[0].id] = Choice::theirs;
  auto kept = merge3(t.base.current(), carol.current(), dave.current(), theirs);
  REQUIRE(kept);
  REQUIRE(kept->merged);
  CHECK(kept->merged->label_by_name("stool")->color == model::Rgb8{9, 9, 9});
  CHECK(kept->merged->label_by_name("stool (2)")->color == model::Rgb8{1, 2, 3});
}

TEST_CASE("HIST-40: the merge change records who chose what for every conflict, and the record survives a reload") {
  auto t = labelled_base();
  History alice = loaded(t.base, 1), bob = loaded(t.base, 2);
  label(alice, t.floor, "floor");
  label(bob, t.floor, "ground");
  const RegionId wall = t.base.current().region_ids_sorted().back();
  label(alice, wall, "wall");
  label(bob, wall, "partition");
  auto listed = merge3(t.base.current(), alice.current(), bob.current());
  REQUIRE(listed);
  REQUIRE(listed->conflicts.size() == 2);
  MergeOptions options;
  options.choices[listed->conflicts[0].id] = Choice::theirs;
  options.prefer = Side::ours;  // the other one by --prefer
  ChoiceAuthors authors{{listed->conflicts[0].id, {"Lead Annotator", 1234}}};
  auto m = merge_histories(alice, bob, nullptr, options, meta("Merge bob"), authors);
  REQUIRE_MESSAGE(m, testing::error_text(m));
  REQUIRE(m->history);
  const Change& change = m->history->changes().back();
  REQUIRE(change.resolutions.size() == 2);
  for (const auto& r : change.resolutions) {
    if (r.conflict == listed->conflicts[0].id) {
      CHECK(r.choice == "theirs");
      CHECK(r.author == "Lead Annotator");
      CHECK(r.time_ms == 1234);
      CHECK_FALSE(r.by_prefer);
    } else {
      CHECK(r.conflict == listed->conflicts[1].id);
      CHECK(r.choice == "ours");
      CHECK(r.by_prefer);
    }
    CHECK(r.kind == "region");
  }
  // HIST-41: a resolution naming no choice is refused when a history is restored.
  auto bad = change;
  bad.resolutions[0].choice = "mine";
  std::vector<Change> changes(m->history->changes().begin(), m->history->changes().end() - 1);
  changes.push_back(bad);
  auto restored = History::restored(m->history->base(), changes, m->history->current());
  CHECK(testing::error_text(restored).find("none of ours, theirs, base") != std::string::npos);
}

namespace {

// The truth: a segmented grid whose regions carry labels. Each annotator perturbs it in a part of
// the scene of its own: supervertices moved to a neighbouring region, regions relabelled.
struct VoteScene {
  History base;
  History truth;
  std::vector<History> annotators;
  std::vector<std::vector<bool>> moved;  // per annotator, per supervertex
  std::vector<std::set<RegionId>> relabelled;
};

VoteScene vote_scene(std::uint64_t seed) {
  History base(testing::segmented_grid(32, 32, 2, 4, 0, seed).current(), UuidGenerator(seed));
  History truth = loaded(base, seed + 1);
  const auto regions = truth.current().region_ids_sorted();
  const char* names[] = {"floor", "wall", "chair", "table", "sofa"};
  for (std::size_t i = 0; i < regions.size(); ++i) label(truth, regions[i], names[i % 5]);
  VoteScene v{base, truth, {}, {}, {}};
  std::mt19937_64 rng(seed * 31);
  const std::size_t n = truth.current().supervertex_count();
  for (int k = 0; k < 3; ++k) {
    History h = loaded(truth, seed * 100 + static_cast<std::uint64_t>(k));
    std::vector<bool> moved(n, false);
    std::set<RegionId> relabelled;
    REQUIRE(h.edit(meta("perturb"), [&](ChangeBuilder& b) -> Status {
      for (std::size_t s = 0; s < n; ++s) {
        if (rng() % 5 != 0) continue;  // a fifth of the supervertices
        const auto sv = static_cast<model::SupervertexIndex>(s);
        const RegionId from = b.document().region_of(sv);
        if (b.document().region(from)->supervertices.size() < 2) continue;
        const RegionId to = regions[(std::find(regions.begin(), regions.end(), from) - regions.begin() + 1 + k) % regions.size()];
        SM_TRY(b.assign(std::span(&sv, 1), to));
        moved[s] = true;
      }
      for (const RegionId r : regions) {
        if (rng() % 4 != 0 || !b.document().has_region(r)) continue;
        const LabelId other = b.document().label_by_name(names[(k + 2) % 5])->id;
        if (b.document().region(r)->annotation.label == other) continue;
        SM_TRY(b.set_region_label(r, other));
        relabelled.insert(r);
      }
      return Status{};
    }));
    v.annotators.push_back(std::move(h));
    v.moved.push_back(std::move(moved));
    v.relabelled.push_back(std::move(relabelled));
  }
  return v;
}

}  // namespace

TEST_CASE("MRG-60: a vote of three annotators recovers the truth wherever two of them agree with it") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    CAPTURE(seed);
    auto v = vote_scene(seed);
    std::vector<const History*> sides;
    for (const auto& h : v.annotators) sides.push_back(&h);
    auto voted = vote_histories(v.base, sides, {}, meta("Vote"));
    REQUIRE_MESSAGE(voted, testing::error_text(voted));
    // Where all three moved a supervertex (each elsewhere) the vote ties: resolve those to base.
    VoteOptions options;
    for (const auto& t : voted->vote.ties) options.choices[t.id] = VoteChoice{true, 0};
    if (!voted->history) {
      voted = vote_histories(v.base, sides, options, meta("Vote"));
      REQUIRE_MESSAGE(voted, testing::error_text(voted));
    }
    REQUIRE(voted->history);
    const auto& doc = voted->history->current();
    const auto& truth = v.truth.current();
    std::size_t recovered = 0;
    for (std::size_t s = 0; s < doc.supervertex_count(); ++s) {
      const int agree = !v.moved[0][s] + !v.moved[1][s] + !v.moved[2][s];
      const auto sv = static_cast<model::SupervertexIndex>(s);
      if (agree >= 2) {
        CHECK(doc.region_of(sv) == truth.region_of(sv));
        ++recovered;
      }
    }
    CHECK(recovered > doc.supervertex_count() / 2);
    for (const RegionId r : truth.region_ids_sorted()) {
      const int agree = !v.relabelled[0].contains(r) + !v.relabelled[1].contains(r) + !v.relabelled[2].contains(r);
      if (agree >= 2 && doc.has_region(r)) CHECK(annotation_of(doc, r) == annotation_of(truth, r));
    }
    // MRG-64: every region's agreement is recorded, and the merge change names all three sides.
    for (const auto& a : voted->vote.agreement) {
      CHECK(a.agreed <= 3);
      CHECK(doc.metadata().at(agreement_key(a.region)) == std::to_string(a.agreed) + "/3");
    }
    const Change& change = voted->history->changes().back();
    CHECK(change.merge_parent == v.annotators[1].head());
    CHECK(change.merged.size() == 2);  // the other two annotators' perturbations (their labels are shared)
    CHECK(voted->history->replay()->content_hash() == doc.content_hash());
  }
}

TEST_CASE("MRG-72: Fleiss' kappa on the textbook example (Fleiss 1971, as Wikipedia gives it)") {
  // 10 items, 14 raters, 5 categories: κ = 0.210.
  const std::vector<std::size_t> counts = {0, 0, 0, 0, 14, 0, 2, 6, 4, 2, 0, 0, 3, 5, 6, 0, 3, 9, 2, 0, 2, 2, 8, 1, 1,
                                           7, 7, 0, 0, 0, 3, 2, 6, 3, 0, 2, 5, 3, 2, 2, 6, 5, 2, 1, 0, 0, 2, 2, 3, 7};
  const auto k = algo::fleiss_kappa(counts, 5);
  REQUIRE(k.kappa);
  CHECK(*k.kappa == doctest::Approx(0.2099).epsilon(0.001));
  CHECK(k.observed == doctest::Approx(0.378).epsilon(0.001));
  CHECK(k.expected == doctest::Approx(0.213).epsilon(0.002));
  // Everyone in one category: chance agreement is 1, κ undefined.
  CHECK_FALSE(algo::fleiss_kappa(std::vector<std::size_t>{3, 0, 3, 0}, 2).kappa);
}

TEST_CASE("MRG-70: agreement of hand-made annotators: identical ones agree fully, a disagreement shows per class") {
  // 8×8 grid, 2×2 blocks: 16 supervertices of 4 vertices each... of one region each (per_region 1).
  History base(testing::segmented_grid(8, 8, 2, 1, 0, 7).current(), UuidGenerator(7));
  const auto regions = base.current().region_ids_sorted();
  REQUIRE(regions.size() >= 4);
  History a = loaded(base, 1);
  label(a, regions[0], "chair");
  label(a, regions[1], "chair");
  History b = loaded(a, 2), c = loaded(a, 3);
  std::vector<const model::Document*> same{&a.current(), &b.current(), &c.current()};
  auto r = agreement(same);
  REQUIRE_MESSAGE(r, testing::error_text(r));
  CHECK(r->mean_oce == doctest::Approx(0.0));
  REQUIRE(r->classes.size() == 1);
  CHECK(r->classes[0].agreement == doctest::Approx(1.0));
  // Every labelled item "chair" by all three: agreement is total, and so is chance: κ undefined.
  CHECK(r->observed == doctest::Approx(1.0));
  CHECK_FALSE(r->fleiss_kappa);
  // c labels region 1 "table" instead, and region 2 too: chair agreement drops, κ below 1.
  label(c, regions[1], "table");
  label(c, regions[2], "table");
  std::vector<const model::Document*> differ{&a.current(), &b.current(), &c.current()};
  auto d = agreement(differ);
  REQUIRE(d);
  const auto& sv_of = a.current();
  const double chair_size = static_cast<double>(sv_of.vertices_of(regions[0]).size());
  const double one = static_cast<double>(sv_of.vertices_of(regions[1]).size());
  // chair: a∩b = both regions; a∩c = region 0 of regions 0+1; b∩c the same.
  const double expected_chair = (1.0 + 2 * chair_size / (chair_size + one)) / 3.0;
  for (const auto& k : d->classes) {
    if (k.label == "chair") CHECK(k.agreement == doctest::Approx(expected_chair));
    if (k.label == "table") {
      CHECK(k.annotators == 1);
      CHECK(k.agreement == doctest::Approx(0.0));  // a and b never used it: pairs with c score 0
    }
  }
  // Fleiss over the 3 labelled supervertices (regions 0, 1, 2 are one supervertex each):
  // item 0: chair ×3; item 1: chair ×2, table ×1; item 2: unlabelled ×2, table ×1.
  // P = 1, 1/3, 1/3 → P̄ = 5/9; p = chair 5/9, table 2/9, unlabelled 2/9 → P̄e = 33/81.
  REQUIRE(d->fleiss_kappa);
  CHECK(*d->fleiss_kappa == doctest::Approx((5.0 / 9 - 33.0 / 81) / (1 - 33.0 / 81)));
  CHECK(d->items == 3);
  // Labels do not change regions: the OCE of the partitions is still 0.
  CHECK(d->mean_oce == doctest::Approx(0.0));
}

TEST_CASE("MRG-82: a review picks per conflict, undoes and redoes each pick, applies a side to all left, then is ready") {
  auto t = labelled_base();
  History alice = loaded(t.base, 1), bob = loaded(t.base, 2);
  const auto ids = t.base.current().region_ids_sorted();
  for (std::size_t i = 0; i < 3; ++i) {
    label(alice, ids[i], "a" + std::to_string(i));
    label(bob, ids[i], "b" + std::to_string(i));
  }
  auto review = MergeReview::start(alice, bob, meta("Merge bob"));
  REQUIRE_MESSAGE(review, testing::error_text(review));
  REQUIRE(review->conflicts().size() == 3);
  CHECK(review->remaining() == 3);
  CHECK_FALSE(review->ready());
  const std::string first = review->conflicts()[0].id;
  // The focus of a region conflict is the region on each side, with bounds to frame.
  const auto focus = review->focus(first);
  CHECK_FALSE(focus.ours.empty());
  CHECK(focus.ours == focus.theirs);
  CHECK_FALSE(focus.bounds.isEmpty());
  REQUIRE(review->pick(first, Choice::theirs, "lead", 10));
  CHECK(review->remaining() == 2);
  REQUIRE(review->undo());
  CHECK(review->remaining() == 3);
  REQUIRE(review->redo());
  CHECK(review->remaining() == 2);
  CHECK(testing::error_text(review->pick("0000000000000000", Choice::ours, "lead", 11)).find("no conflict") != std::string::npos);
  REQUIRE(review->pick_remaining(Choice::ours, "lead", 12));
  CHECK(review->remaining() == 0);
  REQUIRE(review->ready());
  // Undo of "all remaining" takes back both of its picks at once.
  REQUIRE(review->undo());
  CHECK(review->remaining() == 2);
  REQUIRE(review->redo());
  const Change* change = review->merge_change();
  REQUIRE(change);
  CHECK(change->parent == alice.head());
  CHECK(change->resolutions.size() == 3);
  for (const auto& r : change->resolutions) CHECK(r.choice == (r.conflict == first ? "theirs" : "ours"));
  // Committed on ours, the merge is the same as the CLI's with the same choices.
  MergeOptions same;
  for (const auto& r : change->resolutions) same.choices[r.conflict] = *parse_choice(r.choice);
  auto cli = merge3(t.base.current(), alice.current(), bob.current(), same);
  REQUIRE(cli);
  REQUIRE(cli->merged);
  History committed = alice;
  REQUIRE(committed.commit(*change));
  CHECK(committed.current().content_hash() == cli->merged->content_hash());
}
