// Save and open times and file size of a generated 1.5M-vertex annotated document, against
// the same mesh as binary PLY (issue: native document file). Baseline in the same run: the
// PLY's size. The import-versus-plain-read figures (OpenMesh, fread) are mesh_import_bench's.
#include <cstdio>
#include <filesystem>
#include <random>

#include "format/atomic_file.hpp"
#include "format/document_file.hpp"
#include "format/document_store.hpp"
#include "format/mesh_io.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

// A grid with sensor-like noise: 1 mm position jitter, textured colours (so the arrays do not
// compress better than a real scan's would).
std::shared_ptr<const model::Mesh> noisy_grid(std::uint32_t side) {
  auto grid = testing::grid_mesh(side, side);
  model::MeshData data;
  std::mt19937 rng(3);
  std::normal_distribution<float> jitter(0.0f, 0.001f);
  std::uniform_int_distribution<int> texture(0, 40);
  data.positions.assign(grid->positions().begin(), grid->positions().end());
  for (auto& p : data.positions) p += model::Vec3f(jitter(rng), jitter(rng), jitter(rng));
  data.faces.assign(grid->faces().begin(), grid->faces().end());
  data.colors.assign(grid->colors().begin(), grid->colors().end());
  for (auto& c : data.colors)
    for (auto& ch : c) ch = static_cast<std::uint8_t>(std::min(255, ch + texture(rng)));
  return *model::Mesh::create(std::move(data));
}

// Segmented into ~2,400 supervertices in ~500 regions, labelled, with 100 changes of history.
ops::History annotated(std::uint32_t side) {
  ops::History h(model::Document(noisy_grid(side)), ops::UuidGenerator(1));
  auto seg = testing::block_segmentation(side, side, 25);
  std::vector<std::uint32_t> region_of(seg->supervertex_count());
  for (std::size_t s = 0; s < region_of.size(); ++s) region_of[s] = static_cast<std::uint32_t>(s / 5);
  std::vector<model::RegionAnnotation> regions(region_of.size() / 5 + 1);
  SM_ASSERT(h.edit({"bench", 0, "Segment", ""}, [&](ops::ChangeBuilder& b) -> Status {
               SM_TRY(b.create_label("chair", {200, 0, 0}, 5));
               SM_TRY(b.create_label("table", {0, 200, 0}, 7));
               return b.replace_segmentation(seg, region_of, regions);
             }).has_value(), "segment");
  std::mt19937_64 rng(2);
  for (int i = 0; i < 100; ++i) {
    const auto ids = h.current().region_ids_sorted();
    SM_ASSERT(h.edit({"bench", 0, "Label", ""}, [&](ops::ChangeBuilder& b) {
                 return b.set_region_label(ids[rng() % ids.size()], h.current().labels().begin()->first);
               }).has_value(), "label");
  }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  const std::uint32_t side = quick ? 300 : 1225;  // 1225² ≈ 1.5M vertices
  const int runs = quick ? 3 : 5;
  bench::Report report("format");
  testing::TempDir dir;
  const auto smk = dir.path() / "scene.smk";
  const auto ply = dir.path() / "scene.ply";

  const ops::History h = annotated(side);
  std::printf("# %zu vertices, %zu faces, %zu supervertices, %zu changes\n", h.current().mesh().vertex_count(),
              h.current().mesh().face_count(), h.current().supervertex_count(), h.version());

  const double save = bench::median_seconds(runs, [&] { SM_ASSERT(format::save_document(smk, h).ok(), "save"); });
  report.figure("save", save, "s");
  const double open = bench::median_seconds(runs, [&] { SM_ASSERT(format::load_document(smk).has_value(), "open"); });
  report.figure("open", open, "s", 0.25);

  // CLI-20: a CLI verb folds its journal as it ends. On a document opened from its file (the
  // mesh's stored bytes reused, FMT-22), one label change: its journal append (what the verb
  // cost before the fold, the baseline) and the fold itself.
  {
    auto store = format::DocumentStore::open(smk, format::OpenMode::write);
    SM_ASSERT(store.has_value(), "open for writing");
    const auto ids = store->history().current().region_ids_sorted();
    const auto label = store->history().current().labels().begin()->first;
    int r = 0;
    const double append = bench::median_seconds(runs, [&] {
      const auto region = ids[static_cast<std::size_t>(r) * 7 % ids.size()];
      const auto to = store->history().current().region(region)->annotation.label == label ? model::LabelId::none : label;
      ++r;
      SM_ASSERT(store->edit({"bench", 0, "Label", ""}, [&](ops::ChangeBuilder& b) { return b.set_region_label(region, to); })
                    .has_value(),
                "edit");
    });
    const double fold = bench::median_seconds(runs, [&] {
      const auto region = ids[static_cast<std::size_t>(r) * 7 % ids.size()];
      const auto to = store->history().current().region(region)->annotation.label == label ? model::LabelId::none : label;
      ++r;
      SM_ASSERT(store->edit({"bench", 0, "Label", ""}, [&](ops::ChangeBuilder& b) { return b.set_region_label(region, to); })
                    .has_value(),
                "edit");
      SM_ASSERT(store->save().ok(), "fold");
    });
    report.figure("cli_edit_journal_append_baseline", append, "s");
    report.figure("cli_edit_append_and_fold", fold, "s");
  }

  SM_ASSERT(format::write_ply(ply, h.current().mesh()).ok(), "ply");
  const double import = bench::median_seconds(runs, [&] { SM_ASSERT(format::read_mesh(ply).has_value(), "import"); });
  report.figure("import_binary_ply", import, "s");

  const double smk_size = static_cast<double>(std::filesystem::file_size(smk));
  const double ply_size = static_cast<double>(std::filesystem::file_size(ply));
  report.figure("file_size", smk_size / (1 << 20), "MiB");
  report.figure("baseline_binary_ply_size", ply_size / (1 << 20), "MiB");
  report.figure("file_over_binary_ply", smk_size / ply_size, "x", 0.6);
  return 0;
}
