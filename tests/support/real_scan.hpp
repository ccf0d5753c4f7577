#pragma once
// The real ScanNet scan scene0000_00 as a new user meets it (issue 21): the scan imported with
// its annotation as the ground truth, and the plain mesh imported and segmented with the
// defaults. Only when ../shared/data is present (never committed); callers skip otherwise.

#include <filesystem>
#include <optional>

#include "format/label_table.hpp"
#include "format/scene_import.hpp"
#include "ops/segment.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/shared_data.hpp"

namespace sm::testing {

struct RealScan {
  ops::History truth{model::Document(grid_mesh(2, 2))};
  ops::History doc{model::Document(grid_mesh(2, 2))};
};

inline std::filesystem::path real_scan_dir() { return shared_data_dir() / "scannet" / "scene0000_00"; }
inline bool has_real_scan() { return std::filesystem::exists(real_scan_dir() / "scene0000_00.aggregation.json"); }

// `segment_request` segments the plain document (the defaults: what a new user gets).
inline Result<RealScan> load_real_scan(const ops::SegmentRequest& segment_request = {}) {
  const auto dir = real_scan_dir();
  auto table = format::read_label_table(dir / "scannet-labels.combined.tsv");
  if (!table) return table.error();
  auto truth = format::read_scannet_import(dir, {&*table, true});
  if (!truth) return truth.error();
  auto plain = format::read_mesh_import(dir / "scene0000_00_vh_clean_2.ply");
  if (!plain) return plain.error();
  RealScan scan;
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
