// Diff and three-way merge (issue "Diff and three-way merge") of two 1.5M-vertex documents, each
// 1,000 changes past their common base (labels, merges, extracts, notes — the refinement
// commands), median of 5 runs:
//   diff_1500k             ops::diff of the two histories                    target 1 s
//   merge_1500k            ops::merge_histories (merge3, transition, commit) target 1 s
//   merge3_1500k           the entity-wise merge alone
//   baseline_copy_1500k    copying one document (what any merge must at least touch)
// `--quick`: 200k vertices, 200 changes, 3 runs.

#include <cstdio>

#include "ops/diff.hpp"
#include "ops/generate.hpp"
#include "ops/merge_history.hpp"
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
  return 0;
}
