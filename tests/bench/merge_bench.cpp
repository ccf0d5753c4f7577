// Diff and three-way merge (issue "Diff and three-way merge") of two 1.5M-vertex documents, each
// 1,000 changes past their common base (labels, merges, extracts, notes — the refinement
// commands), median of 5 runs:
//   diff_1500k             ops::diff of the two histories                    target 1 s
//   merge_1500k            ops::merge_histories (merge3, transition, commit) target 1 s
//   merge3_1500k           the entity-wise merge alone
//   baseline_copy_1500k    copying one document (what any merge must at least touch)
// `--quick`: 200k vertices, 200 changes, 3 runs.

#include <cstdio>
#include <random>

#include "ops/diff.hpp"
#include "ops/generate.hpp"
#include "ops/label_set.hpp"
#include "ops/merge_history.hpp"
#include "ops/refine.hpp"
#include "ops/segment.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using model::LabelId;
using model::RegionId;

namespace {

// `count` random refinement changes by one annotator.
ops::History annotate(const ops::History& base, std::uint64_t seed, int count) {
  auto h = *ops::History::restored(base.base(), base.changes(), base.current(), ops::UuidGenerator(seed));
  std::mt19937_64 rng(seed);
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  int made = 0;
  while (made < count) {
    const auto ids = h.current().region_ids_sorted();
    const int kind = static_cast<int>(rng() % 4);
    auto done = h.edit(testing::meta("bench"), [&](ops::ChangeBuilder& b) -> Status {
      const auto& doc = b.document();
      const RegionId r = ids[pick(ids.size())];
      if (kind == 0) {
        const std::string name = "label " + std::to_string(pick(40));
        const auto* existing = doc.label_by_name(name);
        LabelId id = existing ? existing->id : LabelId::none;
        if (!existing) {
          auto created = ops::create_label(b, {name, std::nullopt, std::nullopt, std::nullopt});
          if (!created) return created.error();
          id = *created;
        }
        return ops::label_region(b, r, id);
      }
      if (kind == 1 && ids.size() > 50) {
        auto m = ops::merge_regions(b, std::vector{r, ids[pick(ids.size())]});
        return m ? Status{} : Status{m.error()};
      }
      if (kind == 2 && doc.region(r)->supervertices.size() > 2) {
        const auto& members = doc.region(r)->supervertices;
        auto e = ops::extract_supervertices(b, std::vector{members[pick(members.size())]});
        return e ? Status{} : Status{e.error()};
      }
      return b.set_region_note(r, "note " + std::to_string(rng() % 1000));
    });
    if (done && *done) ++made;
  }
  return h;
}

}  // namespace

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
  const auto alice = annotate(base, 11, changes), bob = annotate(base, 22, changes);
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
