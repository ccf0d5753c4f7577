// Diff and three-way merge (issue "Diff and three-way merge") of two 1.5M-vertex documents, each
// 1,000 changes past their common base (labels, merges, extracts, notes — the refinement
// commands), median of 5 runs:
//   diff_1500k             ops::diff of the two histories                    target 1 s
//   merge_1500k            ops::merge_histories (merge3, transition, commit) target 1 s
//   merge3_1500k           the entity-wise merge alone
//   baseline_copy_1500k    copying one document (what any merge must at least touch)
//   resolve500_1500k       merge3 with 500 region conflicts each given its own choice     target 0.2 s
//   resolve500_history_1500k  the same through merge_histories (with the resolutions recorded)
//   baseline_prefer500_1500k  merge3 of the same documents with --prefer (no per-conflict choice)
//   vote5_1500k            ops::vote of five annotators (200 changes each)                 target 1 s
//   vote5_history_1500k    ops::vote_histories: the vote recorded as a merge change
//   focus_1500k            ops::MergeReview::focus of one of the 500 conflicts: what framing a
//                          conflict in the app needs (both sides' supervertices, their bounds)  target 0.05 s
// `--quick`: 200k vertices, 200 changes, 3 runs.

#include <cstdio>

#include "ops/diff.hpp"
#include "ops/label_set.hpp"
#include "ops/refine.hpp"
#include "ops/vote.hpp"
#include "ops/generate.hpp"
#include "ops/merge_history.hpp"
#include "ops/merge_review.hpp"
#include "ops/segment.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/random_annotator.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  const int runs = quick ? 3 : 5, changes = quick ? 200 : 1000;
  const std::size_t target = quick ? 200'000 : 1'500'000;
  const std::string tag = quick ? "200k" : "1500k";
  std::printf("generating and segmenting a %zu-vertex room, then %d changes per annotator ...\n", target, changes);
  ops::GenerateRequest request;
  request.scene.seed = 1;
  request.scene.target_vertices = target;
  request.frames.count = 0;
  auto scene = ops::generate(request);
  SM_ASSERT(scene.has_value(), "generate");
  ops::History base = ops::scene_document(*scene, request);
  // Fine supervertex regions, so that 1,000 merges and extracts find work.
  SM_ASSERT(base.edit(testing::meta("Segment"), [](ops::ChangeBuilder& b) -> Status {
                  ops::SegmentRequest r;
                  r.group_regions = false;
                  auto s = ops::segment(b, r);
                  return s ? Status{} : Status{s.error()};
                }).has_value(),
            "segment");
  const auto alice = testing::annotate_randomly(base, 11, changes), bob = testing::annotate_randomly(base, 22, changes);
  bench::Report report("merge");
  std::printf("%zu supervertices; %zu and %zu changes\n", base.current().supervertex_count(), alice.changes().size(),
              bob.changes().size());

  ops::DocumentDiff d;
  const double diff_s = bench::median_seconds(runs, [&] { d = *ops::diff(alice, bob); });
  report.figure("diff_" + tag, diff_s, "s", 1.0);
  report.figure("diff_" + tag + "_moves", static_cast<double>(d.moved.size()), "count");

  std::size_t conflicts = 0;
  const double merge3_s = bench::median_seconds(runs, [&] {
    auto m = ops::merge3(base.current(), alice.current(), bob.current(), {ops::Side::ours});
    if (!m) std::fprintf(stderr, "merge3: %s\n", m.error().what().c_str());
    SM_ASSERT(m.has_value() && m->merged.has_value(), "merge3");
    conflicts = m->conflicts.size();
  });
  report.figure("merge3_" + tag, merge3_s, "s");
  report.figure("merge_" + tag + "_conflicts", static_cast<double>(conflicts), "count");
  std::size_t ops_count = 0;
  const double merge_s = bench::median_seconds(runs, [&] {
    auto m = ops::merge_histories(alice, bob, nullptr, {ops::Side::ours}, testing::meta("Merge"));
    SM_ASSERT(m.has_value() && m->history.has_value(), "merge");
    ops_count = m->history->changes().back().ops.size();
  });
  report.figure("merge_" + tag, merge_s, "s", 1.0);
  report.figure("merge_" + tag + "_change_ops", static_cast<double>(ops_count), "count");
  const double copy_s = bench::median_seconds(runs, [&] {
    model::Document copy = alice.current();
    SM_ASSERT(copy.region_count() > 0, "copy");
  });
  report.figure("baseline_copy_" + tag, copy_s, "s");

  // Two annotators label the same 500 regions differently: 500 region conflicts.
  auto label_all = [&](std::uint64_t seed, const std::string& name) {
    auto h = *ops::History::restored(base.base(), base.changes(), base.current(), ops::UuidGenerator(seed));
    const auto ids = h.current().region_ids_sorted();
    SM_ASSERT(ids.size() >= 500, "500 regions");
    SM_ASSERT(h.edit(testing::meta("Label 500"), [&](ops::ChangeBuilder& b) -> Status {
                  auto label = ops::create_label(b, {name, std::nullopt, std::nullopt, std::nullopt});
                  if (!label) return label.error();
                  for (std::size_t i = 0; i < 500; ++i) SM_TRY(ops::label_region(b, ids[i * (ids.size() / 500)], *label));
                  return Status{};
                }).has_value(),
              "label 500");
    return h;
  };
  const auto lead_a = label_all(31, "kitchen floor"), lead_b = label_all(32, "bedroom floor");
  auto listed = ops::merge3(base.current(), lead_a.current(), lead_b.current());
  SM_ASSERT(listed.has_value() && listed->conflicts.size() == 500, "500 conflicts");
  ops::MergeOptions per_conflict;
  for (std::size_t i = 0; i < listed->conflicts.size(); ++i)
    per_conflict.choices[listed->conflicts[i].id.substr(0, 8)] = i % 2 ? ops::Choice::ours : ops::Choice::theirs;
  const double resolve_s = bench::median_seconds(runs, [&] {
    auto m = ops::merge3(base.current(), lead_a.current(), lead_b.current(), per_conflict);
    SM_ASSERT(m.has_value() && m->merged.has_value(), "resolve 500");
  });
  report.figure("resolve500_" + tag, resolve_s, "s", 0.2);
  const double prefer_s = bench::median_seconds(runs, [&] {
    auto m = ops::merge3(base.current(), lead_a.current(), lead_b.current(), {ops::Side::ours});
    SM_ASSERT(m.has_value() && m->merged.has_value(), "prefer 500");
  });
  report.figure("baseline_prefer500_" + tag, prefer_s, "s");
  const double resolve_history_s = bench::median_seconds(runs, [&] {
    auto m = ops::merge_histories(lead_a, lead_b, nullptr, per_conflict, testing::meta("Merge"));
    SM_ASSERT(m.has_value() && m->history.has_value() && m->history->changes().back().resolutions.size() == 500,
              "resolve 500 history");
  });
  report.figure("resolve500_history_" + tag, resolve_history_s, "s");
  auto review = ops::MergeReview::start(lead_a, lead_b, testing::meta("Merge"));
  SM_ASSERT(review.has_value() && review->conflicts().size() == 500, "review");
  std::size_t k = 0;
  const double focus_s = bench::median_seconds(runs, [&] {
    const auto f = review->focus(review->conflicts()[(k++ * 97) % 500].id);
    SM_ASSERT(!f.bounds.isEmpty(), "focus");
  });
  report.figure("focus_" + tag, focus_s, "s", 0.05);

  // Five annotators, each 200 random changes past the base.
  std::vector<ops::History> five;
  for (std::uint64_t k = 0; k < 5; ++k) five.push_back(testing::annotate_randomly(base, 100 + k, quick ? 100 : 200));
  std::vector<const model::Document*> states;
  std::vector<const ops::History*> histories;
  for (const auto& h : five) {
    states.push_back(&h.current());
    histories.push_back(&h);
  }
  ops::VoteOptions first_wins;
  first_wins.prefer = 0;  // ties to the first annotator: the bench measures the vote, not the choosing
  std::size_t ties = 0;
  const double vote_s = bench::median_seconds(runs, [&] {
    auto v = ops::vote(base.current(), states, first_wins);
    SM_ASSERT(v.has_value() && v->merged.has_value(), "vote");
    ties = v->ties.size();
  });
  report.figure("vote5_" + tag, vote_s, "s", 1.0);
  report.figure("vote5_" + tag + "_ties", static_cast<double>(ties), "count");
  const double vote_history_s = bench::median_seconds(runs, [&] {
    auto v = ops::vote_histories(base, histories, first_wins, testing::meta("Vote"));
    SM_ASSERT(v.has_value() && v->history.has_value(), "vote history");
  });
  report.figure("vote5_history_" + tag, vote_history_s, "s");
  return 0;
}
