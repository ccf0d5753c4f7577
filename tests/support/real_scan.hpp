#pragma once
// scene0000_00 of ../shared/data as a user imports it (`scenemark import scannet … --tsv
// scannet-labels.combined.tsv --allow-unknown-labels`): the mesh and its annotation's objects per
// vertex under the void rule (SEG-35: unlabelled segments −1). Header-only: the real-scan test
// and segment_bench read it the same way. Needs sm_format.

#include <optional>

#include "format/label_table.hpp"
#include "format/scene_import.hpp"
#include "ops/evaluate.hpp"
#include "ops/history.hpp"
#include "tests/support/shared_data.hpp"

namespace sm::testing {

struct RealScan {
  std::shared_ptr<const model::Mesh> mesh;
  std::vector<std::int32_t> truth;  // object per vertex, −1 void
  std::size_t objects = 0;          // labelled truth regions
  std::vector<std::string> name;    // per object id: its label ("" for a void one)
};

// Empty when the data is absent; a present but unreadable scan is an error (thrown: a test bug).
inline std::optional<RealScan> load_scene0000_00() {
  const auto dir = shared_data_dir() / "scannet" / "scene0000_00";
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

}  // namespace sm::testing
