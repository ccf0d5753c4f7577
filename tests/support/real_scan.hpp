#pragma once
// The real ScanNet scan scene0000_00 of ../shared/data (never committed; callers skip when it is
// absent), read two ways. Header-only; needs sm_format and sm_ops.
// - `load_scene0000_00`: as a user imports it (`scenemark import scannet … --tsv
//   scannet-labels.combined.tsv --allow-unknown-labels`): the mesh and its annotation's objects
//   per vertex under the void rule (SEG-35: unlabelled segments −1). The real-scan segmentation
//   test, segment_bench and segment_sweep read it so.
// - `load_real_scan`: as a new user meets it (issue 21): the scan imported with its annotation as
//   the ground truth document, and the plain mesh imported and segmented with the defaults. The
//   real-scan search test and search_bench read it so.

#include <filesystem>
#include <optional>

#include "format/label_table.hpp"
#include "format/scene_import.hpp"
#include "ops/evaluate.hpp"
#include "ops/history.hpp"
#include "ops/segment.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/shared_data.hpp"

namespace sm::testing {

inline std::filesystem::path real_scan_dir() { return shared_data_dir() / "scannet" / "scene0000_00"; }
inline bool has_real_scan() { return std::filesystem::exists(real_scan_dir() / "scene0000_00.aggregation.json"); }

struct RealScan {
  std::shared_ptr<const model::Mesh> mesh;
  std::vector<std::int32_t> truth;  // object per vertex, −1 void
  std::size_t objects = 0;          // labelled truth regions
  std::vector<std::string> name;    // per object id: its label ("" for a void one)
};

// Empty when the data is absent; a present but unreadable scan is an error (thrown: a test bug).
inline std::optional<RealScan> load_scene0000_00() {
  const auto dir = real_scan_dir();
  if (!std::filesystem::exists(dir / "scene0000_00_vh_clean_2.ply")) return std::nullopt;
  auto table = format::read_label_table(dir / "scannet-labels.combined.tsv");
  if (!table) throw std::runtime_error(table.error().what());
  auto scene = format::read_scannet_import(dir, {&*table, true});
  if (!scene) throw std::runtime_error(scene.error().what());
  ops::History h(model::Document(scene->mesh), ops::UuidGenerator(1));
  auto done = h.edit({"test", 0, scene->title, ""}, scene->first_change);
  if (!done) throw std::runtime_error(done.error().what());
  RealScan out;
  out.mesh = scene->mesh;
  out.truth = ops::truth_objects(h.current(), ops::Unlabelled::void_);
  for (const auto id : h.current().region_ids_sorted()) {
    const auto* label = h.current().label(h.current().region(id)->annotation.label);
    out.name.push_back(label ? label->name : "");
    if (label) ++out.objects;
  }
  return out;
}

struct RealScanDocuments {
  ops::History truth{model::Document(grid_mesh(2, 2))};
  ops::History doc{model::Document(grid_mesh(2, 2))};
};

// `segment_request` segments the plain document (the defaults: what a new user gets).
inline Result<RealScanDocuments> load_real_scan(const ops::SegmentRequest& segment_request = {}) {
  const auto dir = real_scan_dir();
  auto table = format::read_label_table(dir / "scannet-labels.combined.tsv");
  if (!table) return table.error();
  auto truth = format::read_scannet_import(dir, {&*table, true});
  if (!truth) return truth.error();
  auto plain = format::read_mesh_import(dir / "scene0000_00_vh_clean_2.ply");
  if (!plain) return plain.error();
  RealScanDocuments scan;
  scan.truth = ops::History{model::Document(truth->mesh)};
  if (auto done = scan.truth.edit(meta(truth->title.c_str()), truth->first_change); !done) return done.error();
  scan.doc = ops::History{model::Document(plain->mesh)};
  if (auto done = scan.doc.edit(meta(plain->title.c_str()), plain->first_change); !done) return done.error();
  auto segmented = scan.doc.edit(meta("Segment"), [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::segment(b, segment_request);
    return r ? Status{} : Status{r.error()};
  });
  if (!segmented) return segmented.error();
  return scan;
}

}  // namespace sm::testing
