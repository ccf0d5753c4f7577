// Undo/redo cost against history length, replay throughput, content-hash time and history
// memory on a 3.5M-vertex grid with about 10,000 supervertices (issue: core library).
// Baseline: copying the whole document, what a snapshot-per-change undo would pay.
#include <cstdio>
#include <random>

#include "ops/history.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

namespace {

ops::ChangeMeta meta(const char* title) { return {"bench", 0, title, ""}; }

// A history over the segmented grid, one region per supervertex, then `filler` small edits.
ops::History build(std::uint32_t side, std::uint32_t block, std::size_t filler) {
  ops::History h(model::Document(testing::grid_mesh(side, side)), ops::UuidGenerator(1));
  auto seg = testing::block_segmentation(side, side, block);
  std::vector<std::uint32_t> region_of(seg->supervertex_count());
  for (std::size_t s = 0; s < region_of.size(); ++s) region_of[s] = static_cast<std::uint32_t>(s);
  std::vector<model::RegionAnnotation> regions(region_of.size());
  SM_ASSERT(h.edit(meta("Segment"), [&](ops::ChangeBuilder& b) -> Status {
               SM_TRY(b.create_label("chair", {200, 0, 0}));
               return b.replace_segmentation(seg, region_of, regions);
             }).has_value(), "segment");
  std::mt19937_64 rng(2);
  const model::LabelId chair = h.current().labels().begin()->first;
  while (h.version() < filler) {
    const auto& doc = h.current();
    const auto s = static_cast<model::SupervertexIndex>(rng() % doc.supervertex_count());
    const model::RegionId r = doc.region_of(s);
    auto done = h.edit(meta("filler"), [&](ops::ChangeBuilder& b) -> Status {
      switch (rng() % 3) {
        case 0: return b.set_region_label(r, doc.region(r)->annotation.label == chair ? model::LabelId::none : chair);
        case 1: return b.set_region_note(r, "n" + std::to_string(rng() % 1000));
        default: {
          const auto t = static_cast<model::SupervertexIndex>(rng() % doc.supervertex_count());
          const model::SupervertexIndex one[] = {s};
          return b.assign(one, doc.region_of(t));
        }
      }
    });
    SM_ASSERT(done.has_value(), "filler edit");
  }
  return h;
}

// Merges 100 regions, then times undo and redo of that merge (median of `runs` cycles).
void measure_undo(bench::Report& report, ops::History& h, const std::string& tag, int runs) {
  const auto& doc = h.current();
  std::vector<model::RegionId> ids = doc.region_ids_sorted();
  std::vector<model::RegionId> sources;
  for (std::size_t i = 1; i < ids.size() && sources.size() < 99; ++i)
    if (!doc.region(ids[i])->supervertices.empty()) sources.push_back(ids[i]);
  SM_ASSERT(h.edit(meta("Merge 100 regions"), [&](ops::ChangeBuilder& b) {
               return b.merge_regions(ids[0], sources);
             }).has_value(), "merge");
  double undo_total = 0, redo_total = 0;
  std::vector<double> undo_t, redo_t;
  for (int i = 0; i < runs; ++i) {
    undo_t.push_back(bench::median_seconds(1, [&] { SM_ASSERT(h.undo(meta("")).has_value(), "undo"); }));
    redo_t.push_back(bench::median_seconds(1, [&] { SM_ASSERT(h.redo(meta("")).has_value(), "redo"); }));
  }
  std::sort(undo_t.begin(), undo_t.end());
  std::sort(redo_t.begin(), redo_t.end());
  undo_total = undo_t[undo_t.size() / 2];
  redo_total = redo_t[redo_t.size() / 2];
  report.figure("undo_merge100_history" + tag, undo_total * 1e3, "ms", 5.0);
  report.figure("redo_merge100_history" + tag, redo_total * 1e3, "ms", 5.0);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  const std::uint32_t side = quick ? 400 : 1871;   // 1871² ≈ 3.5M vertices
  const std::uint32_t block = quick ? 4 : 19;      // ≈ 9,800 supervertices at full size
  const std::size_t long_history = quick ? 1000 : 10000;
  bench::Report report("history");

  auto short_h = build(side, block, 100);
  std::printf("# %zu vertices, %zu supervertices\n", short_h.current().mesh().vertex_count(),
              short_h.current().supervertex_count());
  measure_undo(report, short_h, "100", 21);
  auto long_h = build(side, block, long_history);
  measure_undo(report, long_h, std::to_string(long_history), 21);

  const double copy = bench::median_seconds(5, [&] {
    model::Document copy = long_h.current();
    SM_ASSERT(copy.region_count() > 0, "copy");
  });
  report.figure("baseline_document_copy", copy * 1e3, "ms");

  const double replay = bench::median_seconds(3, [&] { SM_ASSERT(long_h.replay().has_value(), "replay"); });
  report.figure("replay_throughput", static_cast<double>(long_h.version()) / replay, "changes/s");

  const double hash = bench::median_seconds(5, [&] { SM_ASSERT(long_h.current().content_hash() != 0, "hash"); });
  report.figure("content_hash", hash * 1e3, "ms");
  const double mesh_hash = bench::median_seconds(3, [&] { SM_ASSERT(testing::grid_mesh(side, side) != nullptr, "mesh"); });
  report.figure("baseline_build_and_hash_mesh", mesh_hash * 1e3, "ms");

  const double memory = static_cast<double>(long_h.memory_bytes());
  report.figure("history_memory", memory / (1 << 20), "MiB");
  report.figure("history_memory_per_change", memory / static_cast<double>(long_h.version()), "B");
  report.figure("baseline_document_state", static_cast<double>(long_h.current().mutable_state_bytes()) / (1 << 20), "MiB");
  return 0;
}
