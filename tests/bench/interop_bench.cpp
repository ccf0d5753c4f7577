// ScanNet import and export of a generated 1.5M-vertex room (issue 7: each ≤ 1 s), against
// plain I/O of the same bytes. The room's ground truth is cut into ScanNet-sized segments
// (each instance's vertices in runs of 150, ~10,000 segments, like a real scan's
// over-segmentation) with one labelled region per instance. Median of 3 runs each:
//   baseline_plain_read    every file of the exported folder read into huge-page memory (load_file)
//   import_scannet         read_scannet_scene (mesh, segs.json, aggregation, labels.ply
//                          cross-check) and recording it as one change, as `import scannet` does
//   import_scannet_saved   the same plus writing the .smk document (the whole verb)
//   baseline_plain_write   the exported folder's bytes written as files with write_atomically
//   export_scannet         write_scannet_scene: mesh PLY, segs.json, aggregation, labels.ply
#include <cstdio>
#include <filesystem>
#include <map>

#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "format/ply_binary.hpp"
#include "format/scannet_interop.hpp"
#include "ops/generate.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

model::Document scannet_like_document(std::size_t target_vertices) {
  ops::GenerateRequest request;
  request.scene.seed = 7;
  request.scene.target_vertices = target_vertices;
  request.frames.count = 0;
  auto scene = ops::generate(request);
  SM_ASSERT(scene.has_value(), scene.has_value() ? "" : scene.error().what());
  const auto truth = ops::ground_truth_document(*scene, request).current();
  const auto& instance = scene->scene.instance_of_vertex;
  // Segments: runs of 150 vertices of one instance, in vertex order.
  std::map<std::pair<int, std::size_t>, model::SupervertexIndex> segment_of;
  std::vector<std::size_t> seen(scene->scene.instances.size(), 0);
  model::HugeVector<model::SupervertexIndex> sv(static_cast<std::size_t>(instance.size()));
  std::vector<std::uint32_t> region_of;
  for (std::size_t v = 0; v < sv.size(); ++v) {
    const int i = instance(static_cast<Eigen::Index>(v));
    const auto key = std::pair{i, seen[static_cast<std::size_t>(i)]++ / 150};
    const auto [it, fresh] = segment_of.emplace(key, static_cast<model::SupervertexIndex>(segment_of.size()));
    if (fresh) region_of.push_back(static_cast<std::uint32_t>(i));
    sv[v] = it->second;
  }
  auto segmentation = model::Segmentation::create(std::move(sv));
  SM_ASSERT(segmentation.has_value(), "segmentation");
  ops::History h{model::Document(scene->mesh)};
  SM_ASSERT(h.edit({"bench", 0, "Segments", ""}, [&](ops::ChangeBuilder& b) -> Status {
               std::vector<model::RegionAnnotation> regions;
               for (const auto& inst : scene->scene.instances) {
                 const auto* label = truth.label_by_name(inst.category);
                 auto id = b.document().label_by_name(inst.category)
                               ? Result<model::LabelId>(b.document().label_by_name(inst.category)->id)
                               : b.create_label(label->name, label->color, label->nyu40_id, label->scannet_id);
                 if (!id) return id.error();
                 regions.push_back({*id, ""});
               }
               return b.replace_segmentation(*segmentation, region_of, regions);
             }).has_value(), "document");
  return h.current();
}

std::size_t folder_bytes(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += std::filesystem::file_size(e.path());
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  const auto doc = scannet_like_document(quick ? 100'000 : 1'500'000);
  testing::TempDir dir;
  const auto scan = dir.path() / "scan";
  format::ScannetExportOptions options;
  options.overwrite = true;
  auto first = format::write_scannet_scene(scan, doc, options);
  SM_ASSERT(first.has_value(), first.has_value() ? "" : first.error().what());
  std::printf("# %zu vertices, %zu segments, %zu segGroups; folder %.1f MB (segs.json %.1f MB)\n", doc.mesh().vertex_count(),
              first->segments, first->groups, folder_bytes(scan) / 1e6,
              std::filesystem::file_size(scan / "scene_vh_clean_2.0.010000.segs.json") / 1e6);

  std::map<std::string, std::string> contents;  // what plain_write writes
  for (const auto& e : std::filesystem::directory_iterator(scan)) contents[e.path().filename().string()] = *format::read_file(e.path());
  const auto plain_read = [&] {
    std::size_t bytes = 0;
    for (const auto& e : std::filesystem::directory_iterator(scan)) bytes += format::load_file(e.path())->bytes().size();
    SM_ASSERT(bytes > 0, "plain read");
  };
  const auto import = [&](bool save) {
    auto read = format::read_scannet_scene(scan, {});
    SM_ASSERT(read.has_value() && read->warnings.empty(), read.has_value() ? "warnings" : read.error().what());
    ops::History h{model::Document(read->mesh)};
    SM_ASSERT(h.edit({"bench", 0, "Import", ""}, [&](ops::ChangeBuilder& b) { return format::record_annotation(b, std::move(read->annotation)); })
                  .has_value(), "record");
    if (save) SM_ASSERT(format::DocumentStore::create(dir.path() / "doc.smk", std::move(h), true).has_value(), "save");
  };
  const auto plain_write = [&] {
    const auto out = dir.path() / "plain";
    std::filesystem::create_directories(out);
    for (const auto& [name, bytes] : contents)
      SM_ASSERT(format::write_atomically(out / name, [&](int fd) { return format::write_all(fd, std::as_bytes(std::span(bytes)), name); }).ok(),
                "plain write");
  };
  const auto export_once = [&] { SM_ASSERT(format::write_scannet_scene(scan, doc, options).has_value(), "export"); };

  const int runs = 3;
  const double read = bench::median_seconds(runs, plain_read);
  const double imported = bench::median_seconds(runs, [&] { import(false); });
  const double saved = bench::median_seconds(runs, [&] { import(true); });
  const double written = bench::median_seconds(runs, plain_write);
  const double exported = bench::median_seconds(runs, export_once);

  bench::Report report("interop");
  const std::string size = quick ? "100k" : "1500k";
  report.figure("baseline_plain_read_" + size, read, "s");
  report.figure("import_scannet_" + size, imported, "s", 1.0, "lower");
  report.figure("import_scannet_saved_" + size, saved, "s");
  report.figure("baseline_plain_write_" + size, written, "s");
  report.figure("export_scannet_" + size, exported, "s", 1.0, "lower");
  return 0;
}
