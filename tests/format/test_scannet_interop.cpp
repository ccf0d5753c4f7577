// ScanNet import and export (spec/interop.md, IO-1 … IO-29): round trips on generated scenes,
// the real scene0000_00 when ../shared/data has it, each trap of real files, malformed input.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <set>

#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "format/image_io.hpp"
#include "format/label_png.hpp"
#include "format/labelled_ply.hpp"
#include "format/mesh_io.hpp"
#include "format/scannet_files.hpp"
#include "format/scannet_interop.hpp"
#include "format/scannet_kept.hpp"
#include "ops/generate.hpp"
#include "ops/scannet_categories.hpp"
#include "tests/support/document_shape.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/shared_data.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

// A 4 × 4 grid whose rows are the segments 0, 4, 8, 12 (roots: the first vertex of each row).
constexpr const char* kSegIndices = "[0,0,0,0,4,4,4,4,8,8,8,8,12,12,12,12]";

struct HandmadeScan {
  testing::TempDir dir;
  std::filesystem::path folder = dir.path() / "scene0001_00";

  explicit HandmadeScan(const std::string& aggregation_groups, const std::string& params = R"({"kThresh":"0.01","segMinVerts":"20"})",
                        const std::string& segs_scene = "scene0001_00", const std::string& seg_indices = kSegIndices) {
    std::filesystem::create_directories(folder);
    REQUIRE(format::write_ply(folder / "scene0001_00_vh_clean_2.ply", *testing::grid_mesh(4, 4)).ok());
    write("scene0001_00_vh_clean_2.0.010000.segs.json",
          R"({"params":)" + params + R"(,"sceneId":")" + segs_scene + R"(","segIndices":)" + seg_indices + "}");
    write("scene0001_00.aggregation.json", R"({"sceneId":"scene0001_00","appId":"Aggregator.v1","segGroups":[)" +
                                               aggregation_groups +
                                               R"(],"segmentsFile":"scene0001_00_vh_clean_2.0.010000.segs.json"})");
  }
  void write(const std::string& name, const std::string& text) const { std::ofstream(folder / name) << text; }

  Result<format::ScannetImport> import(const format::LabelTable* table = nullptr, bool allow_unknown = false) const {
    return format::read_scannet_scene(folder, {table, allow_unknown});
  }
};

bool any_contains(const std::vector<std::string>& lines, const std::string& a, const std::string& b = "") {
  for (const auto& l : lines)
    if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// The imported document, built as the import verb does.
model::Document document_of(format::ScannetImport scan) {
  ops::History h{model::Document(scan.mesh)};
  auto done = h.edit(testing::meta("import"), [&](ops::ChangeBuilder& b) { return format::record_annotation(b, std::move(scan.annotation)); });
  REQUIRE_MESSAGE(done, testing::error_text(done));
  REQUIRE(h.current().check_invariants().ok());
  return h.current();
}

ops::GenerateRequest small_scene(std::uint64_t seed) {
  ops::GenerateRequest r;
  r.scene.seed = seed;
  r.scene.target_vertices = 15000;
  r.frames.count = 0;
  return r;
}

std::string group_json(int id, const std::string& label, const std::string& segments, int object_id) {
  return R"({"id":)" + std::to_string(id) + R"(,"objectId":)" + std::to_string(object_id) + R"(,"segments":)" + segments +
         R"(,"label":")" + label + R"("})";
}

}  // namespace

TEST_CASE("IO-20: a generated ground truth exported to ScanNet and imported again keeps its partition, labels and cameras") {
  auto request = small_scene(11);
  request.frames.count = 3;
  request.frames.width = 64;
  request.frames.height = 48;
  auto scene = ops::generate(request);
  REQUIRE(scene);
  const auto truth = ops::ground_truth_document(*scene, request).current();
  testing::TempDir dir;
  auto exported = format::write_scannet_scene(dir.path() / "scan", truth, {});
  REQUIRE_MESSAGE(exported, testing::error_text(exported));
  CHECK(exported->warnings.empty());
  CHECK(exported->groups == truth.region_count());
  auto back = format::read_scannet_scene(dir.path() / "scan", {});
  REQUIRE_MESSAGE(back, testing::error_text(back));
  CHECK_MESSAGE(back->warnings.empty(), joined(back->warnings));
  CHECK(testing::shape_of(document_of(std::move(*back))) == testing::shape_of(truth));
}

TEST_CASE("IO-21: import → export → import preserves the document, and a second export writes the same files") {
  const auto request = small_scene(12);
  auto scene = ops::generate(request);
  REQUIRE(scene);
  testing::TempDir dir;
  REQUIRE(format::write_scannet_scene(dir.path() / "a", ops::ground_truth_document(*scene, request).current(), {}));
  auto first = format::read_scannet_scene(dir.path() / "a", {});
  REQUIRE(first);
  const auto doc = document_of(std::move(*first));
  REQUIRE(format::write_scannet_scene(dir.path() / "b", doc, {}));
  auto second = format::read_scannet_scene(dir.path() / "b", {});
  REQUIRE(second);
  CHECK(testing::shape_of(document_of(std::move(*second))) == testing::shape_of(doc));
  for (const char* name : {"scene_vh_clean_2.0.010000.segs.json", "scene.aggregation.json", "scene_vh_clean_2.labels.ply"})
    CHECK_MESSAGE(*format::read_file(dir.path() / "a" / name) == *format::read_file(dir.path() / "b" / name), name);
}

TEST_CASE("IO-3: segment ids are remapped densely in ascending order and written back as they came") {
  HandmadeScan scan(group_json(0, "chair", "[12,0]", 0));
  auto imported = scan.import();
  REQUIRE_MESSAGE(imported, testing::error_text(imported));
  CHECK(imported->annotation.source_ids == std::vector<std::int64_t>{0, 4, 8, 12});
  const auto doc = document_of(std::move(*imported));
  CHECK(doc.supervertex_count() == 4);
  CHECK(doc.region_count() == 3);  // the chair (rows 0 and 3), rows 1 and 2 alone (IO-5)
  testing::TempDir out;
  REQUIRE(format::write_scannet_scene(out.path() / "x", doc, {}));
  auto segs = format::read_scannet_segs(out.path() / "x" / "scene0001_00_vh_clean_2.0.010000.segs.json");
  REQUIRE(segs);
  CHECK(std::vector<std::int64_t>(segs->seg_indices.begin(), segs->seg_indices.end()) ==
        std::vector<std::int64_t>{0, 0, 0, 0, 4, 4, 4, 4, 8, 8, 8, 8, 12, 12, 12, 12});
  CHECK(segs->params_json == R"({"kThresh":"0.01","segMinVerts":"20"})");
  auto aggregation = format::read_scannet_aggregation(out.path() / "x" / "scene0001_00.aggregation.json");
  REQUIRE(aggregation);
  REQUIRE(aggregation->groups.size() == 1);
  CHECK(aggregation->groups[0].segments == std::vector<std::int64_t>{0, 12});
  CHECK(aggregation->groups[0].label == "chair");
}

TEST_CASE("IO-3: ids of a segmentation replaced since import are not written back, members' vertex indices are") {
  HandmadeScan scan(group_json(0, "chair", "[900]", 0), "{}", "scene0001_00", "[7,7,7,7,7,7,7,7,900,900,900,900,900,900,900,900]");
  auto imported = scan.import();
  REQUIRE(imported);
  model::Document doc = document_of(std::move(*imported));
  auto ids = format::kept_source_ids(doc, format::kScannetSegmentIdsKey);
  REQUIRE(ids);
  CHECK(*ids == std::vector<std::int64_t>{7, 900});
  // Another segmentation of the same mesh: the kept ids no longer apply.
  ops::History h{doc};
  REQUIRE(h.edit(testing::meta("resegment"), [&](ops::ChangeBuilder& b) {
    const std::uint32_t region_of[4] = {0, 1, 2, 3};
    const model::RegionAnnotation regions[4] = {};
    return b.replace_segmentation(testing::block_segmentation(4, 4, 2), region_of, regions);
  }));
  CHECK_FALSE(format::kept_source_ids(h.current(), format::kScannetSegmentIdsKey));
  testing::TempDir out;
  REQUIRE(format::write_scannet_scene(out.path() / "x", h.current(), {}));
  auto segs = format::read_scannet_segs(out.path() / "x" / "scene0001_00_vh_clean_2.0.010000.segs.json");
  REQUIRE(segs);
  CHECK(segs->seg_indices[0] == 0);
  CHECK(segs->seg_indices[3] == 2);
  CHECK(segs->seg_indices[15] == 10);
}

TEST_CASE("IO-7: params may be strings or numbers, both import, are reported and kept as written") {
  const std::pair<std::string, std::string> cases[] = {
      {R"({"kThresh":"0.0001","segMinVerts":"20","minPoints":"750"})", R"("kThresh":"0.0001")"},
      {R"({"kThresh":0.01,"segMinVerts":20})", R"("kThresh":0.01)"},
  };
  for (const auto& [params, kept] : cases) {
    HandmadeScan scan(group_json(0, "chair", "[0]", 0), params);
    auto imported = scan.import();
    REQUIRE_MESSAGE(imported, testing::error_text(imported));
    CHECK_MESSAGE(any_contains(imported->warnings, "segs.json: params", "kept as written"), joined(imported->warnings));
    const auto doc = document_of(std::move(*imported));
    CHECK(doc.metadata().at(format::kScannetParamsKey).find(kept) != std::string::npos);
  }
}

TEST_CASE("IO-8 IO-22: export keeps each unchanged group's id and objectId (1-based ones too), new groups count on") {
  // Rows of the grid: segments 0, 4, 8, 12. Numbers as a real file may have them: 1-based
  // objectIds, ids that differ from them.
  HandmadeScan scan(group_json(7, "chair", "[0]", 1) + "," + group_json(3, "table", "[4,8]", 2));
  auto imported = scan.import();
  REQUIRE(imported);
  CHECK_MESSAGE(any_contains(imported->warnings, "aggregation.json: segGroups[].objectId", "counts from 1"), joined(imported->warnings));
  CHECK_MESSAGE(any_contains(imported->warnings, "export keeps them"), joined(imported->warnings));
  model::Document doc = document_of(std::move(*imported));
  const auto groups_of = [](const model::Document& d, const std::filesystem::path& out) {
    auto written = format::write_scannet_scene(out, d, {});
    REQUIRE_MESSAGE(written, testing::error_text(written));
    auto aggregation = format::read_scannet_aggregation(out / "scene0001_00.aggregation.json");
    REQUIRE(aggregation);
    return aggregation->groups;
  };
  testing::TempDir out;
  auto groups = groups_of(doc, out.path() / "same");
  REQUIRE(groups.size() == 2);
  CHECK(groups[0].label == "chair");
  CHECK(groups[0].id == 7);
  CHECK(groups[0].object_id == 1);
  CHECK(groups[1].label == "table");
  CHECK(groups[1].id == 3);
  CHECK(groups[1].object_id == 2);

  // Relabel the table, and make a new object of the last row: the table keeps its numbers, the
  // new one counts on from the largest kept ones.
  ops::History h(doc);
  REQUIRE(h.edit(testing::meta("edit"), [&](ops::ChangeBuilder& b) -> Status {
    const model::RegionId table = b.document().region_of(1), last = b.document().region_of(3);
    auto desk = b.create_label("desk", {1, 2, 3}, 14, 9);
    if (!desk) return desk.error();
    SM_TRY(b.set_region_label(table, *desk));
    return b.set_region_label(last, *desk);
  }));
  groups = groups_of(h.current(), out.path() / "edited");
  REQUIRE(groups.size() == 3);
  CHECK(groups[0].object_id == 1);
  CHECK(groups[1].label == "desk");
  CHECK(groups[1].id == 3);
  CHECK(groups[1].object_id == 2);
  CHECK(groups[2].label == "desk");
  CHECK(groups[2].id == 8);
  CHECK(groups[2].object_id == 3);
  CHECK(groups[2].segments == std::vector<std::int64_t>{12});

  // A group whose vertices changed is a new group: moving the chair's row into the table changes
  // both, so both get fresh numbers after the largest kept one (here: none is kept).
  ops::History merged(doc);
  REQUIRE(merged.edit(testing::meta("merge"), [&](ops::ChangeBuilder& b) -> Status {
    const std::array<model::SupervertexIndex, 1> chair_row{0};
    return b.assign(chair_row, b.document().region_of(1));
  }));
  groups = groups_of(merged.current(), out.path() / "merged");
  REQUIRE(groups.size() == 1);
  CHECK(groups[0].id == 0);
  CHECK(groups[0].object_id == 0);
}

TEST_CASE("IO-8 IO-24: the 2D instance images export with the kept objectIds, so an existing dataset's PNGs still match") {
  HandmadeScan scan(group_json(5, "chair", "[0,4]", 5) + "," + group_json(9, "table", "[8,12]", 9));
  auto imported = scan.import();
  REQUIRE(imported);
  ops::History h(document_of(std::move(*imported)));
  const model::Frame frame = [] {
    model::Frame f;
    f.intrinsics = {10, 10, 2, 2, 4, 4};
    return f;
  }();
  REQUIRE(h.edit(testing::meta("mask"), [&](ops::ChangeBuilder& b) -> Status {
    auto id = b.add_frame(frame);
    if (!id) return id.error();
    return b.set_mask(*id, model::Mask::filled(4, 4, b.document().region_of(2)));  // the table
  }));
  testing::TempDir out;
  REQUIRE(format::write_scannet_scene(out.path() / "x", h.current(), {}));
  auto instance = format::read_png8(out.path() / "x" / "instance" / "0.png");
  REQUIRE(instance);
  CHECK(instance->pixels.front() == 10);  // objectId 9 + 1, as the scan's own instance PNGs hold
}

TEST_CASE("IO-27: labels.ply's own colours come back on export while the labels are unchanged") {
  HandmadeScan scan(group_json(0, "chair", "[0]", 0) + "," + group_json(1, "table", "[4]", 1));
  // labels.ply with NYU40 ids (chair 5, table 7, 0 elsewhere) in colours that are not the palette's.
  std::vector<std::uint32_t> labels(16, 0);
  std::vector<model::Rgb8> colors(16, model::Rgb8{9, 9, 9});
  for (int v = 0; v < 4; ++v) {
    labels[static_cast<std::size_t>(v)] = 5;
    colors[static_cast<std::size_t>(v)] = {250, 1, 2};
    labels[static_cast<std::size_t>(v + 4)] = 7;
    colors[static_cast<std::size_t>(v + 4)] = {3, 250, 4};
  }
  REQUIRE(format::write_labelled_ply(scan.folder / "scene0001_00_vh_clean_2.labels.ply", *testing::grid_mesh(4, 4), colors, labels));
  auto imported = scan.import();
  REQUIRE_MESSAGE(imported, testing::error_text(imported));
  const auto doc = document_of(std::move(*imported));
  CHECK(doc.metadata().at(format::kScannetLabelsPlyPaletteKey) == "0:090909 5:fa0102 7:03fa04");
  testing::TempDir out;
  REQUIRE(format::write_scannet_scene(out.path() / "x", doc, {}));
  auto mesh = format::read_mesh(out.path() / "x" / "scene0001_00_vh_clean_2.labels.ply");
  REQUIRE(mesh);
  REQUIRE(mesh->colors.size() == 16);
  CHECK(mesh->colors[0] == model::Rgb8{250, 1, 2});
  CHECK(mesh->colors[5] == model::Rgb8{3, 250, 4});
  CHECK(mesh->colors[15] == model::Rgb8{9, 9, 9});
  // A value the file never drew gets the NYU40 palette's colour.
  ops::History h(doc);
  REQUIRE(h.edit(testing::meta("label"), [&](ops::ChangeBuilder& b) -> Status {
    auto sofa = b.create_label("sofa", {1, 1, 1}, 6, 1313);
    if (!sofa) return sofa.error();
    return b.set_region_label(b.document().region_of(3), *sofa);
  }));
  REQUIRE(format::write_scannet_scene(out.path() / "y", h.current(), {}));
  auto relabelled = format::read_mesh(out.path() / "y" / "scene0001_00_vh_clean_2.labels.ply");
  REQUIRE(relabelled);
  const auto sofa_color = ops::nyu40_color(6);
  CHECK(relabelled->colors[15] == model::Rgb8{sofa_color[0], sofa_color[1], sofa_color[2]});
  CHECK(relabelled->colors[0] == model::Rgb8{250, 1, 2});
}

TEST_CASE("IO-4: a repeated segGroup (scene0217_00) becomes one region, and the repeat is reported by position") {
  HandmadeScan scan(group_json(0, "chair", "[0,4]", 0) + "," + group_json(1, "chair", "[4,0]", 1));
  auto imported = scan.import();
  REQUIRE(imported);
  CHECK_MESSAGE(any_contains(imported->warnings, "segGroups[1]", "repeats segGroups[0]"), joined(imported->warnings));
  const auto doc = document_of(std::move(*imported));
  std::size_t chairs = 0;
  for (const auto& [id, r] : doc.regions()) chairs += r.annotation.label != model::LabelId::none;
  CHECK(chairs == 1);
}

TEST_CASE("IO-4: a segment in two groups goes to the later one, as ScanNet's scripts do, and is reported") {
  HandmadeScan scan(group_json(0, "chair", "[0,4]", 0) + "," + group_json(1, "table", "[4,8]", 1));
  auto imported = scan.import();
  REQUIRE(imported);
  CHECK_MESSAGE(any_contains(imported->warnings, "segGroups[1] (id 1, 'table'): segment 4 is also in segGroups[0]"), joined(imported->warnings));
  const auto doc = document_of(std::move(*imported));
  CHECK(doc.label(doc.region(doc.region_of_vertex(5))->annotation.label)->name == "table");
  CHECK(doc.label(doc.region(doc.region_of_vertex(0))->annotation.label)->name == "chair");
}

TEST_CASE("IO-9: a sceneId with a leading '/' or a prefix reads as the folder's scene, and is reported") {
  for (const std::string id : {"/scene0001_00", "scannet.scene0001_00", "/scannet_scene0001_00_vh_clean_2"}) {
    HandmadeScan scan(group_json(0, "chair", "[0]", 0), "{}", id);
    auto imported = scan.import();
    REQUIRE(imported);
    CHECK_MESSAGE(any_contains(imported->warnings, "segs.json: sceneId: '" + id + "'", "read as 'scene0001_00'"), joined(imported->warnings));
    const auto doc = document_of(std::move(*imported));
    CHECK(doc.metadata().at(format::kSceneIdKey) == "scene0001_00");
  }
}

TEST_CASE("IO-7: segment ids given as strings of digits are read, and reported") {
  HandmadeScan scan(R"({"id":0,"objectId":0,"segments":["0","4"],"label":"chair"})", "{}", "scene0001_00",
                    R"([0,0,0,0,"4",4,4,4,8,8,8,8,12,12,12,12])");
  auto imported = scan.import();
  REQUIRE_MESSAGE(imported, testing::error_text(imported));
  CHECK(any_contains(imported->warnings, "segIndices", "1 segment ids are strings"));
  CHECK(any_contains(imported->warnings, "segGroups[0].segments", "2 segment ids are strings"));
}

TEST_CASE("IO-6: labels take their classes from the label table, one missing from it is an error naming the group") {
  auto table = format::parse_label_table("id\traw_category\tcategory\tcount\tnyu40id\n5\tchair\tchair\t1\t5\n", "labels.tsv");
  REQUIRE(table);
  HandmadeScan scan(group_json(0, "chair", "[0]", 0) + "," + group_json(1, "spaceship", "[4]", 1));
  auto failed = scan.import(&*table);
  REQUIRE_FALSE(failed);
  CHECK(failed.error().what().find("scene0001_00.aggregation.json: segGroups[1].label") != std::string::npos);
  CHECK(failed.error().what().find("'spaceship'") != std::string::npos);
  auto lenient = scan.import(&*table, true);
  REQUIRE(lenient);
  CHECK(any_contains(lenient->warnings, "segGroups[1].label: 'spaceship'"));
  const auto doc = document_of(std::move(*lenient));
  const auto* chair = doc.label_by_name("chair");
  REQUIRE(chair);
  CHECK(chair->nyu40_id == 5);
  CHECK(chair->scannet_id == 5);
  CHECK_FALSE(doc.label_by_name("spaceship")->nyu40_id);
}

TEST_CASE("IO-10: labels.ply is cross-checked, NYU40 ids that disagree (label 50 for 39) are reported with the vertex") {
  HandmadeScan scan(group_json(0, "trash can", "[0]", 0));
  std::vector<std::uint32_t> labels(16, 0);
  for (int v = 0; v < 4; ++v) labels[v] = 39;
  const auto mesh = testing::grid_mesh(4, 4);
  std::vector<model::Rgb8> colors(16, model::Rgb8{0, 0, 0});
  REQUIRE(format::write_labelled_ply(scan.folder / "scene0001_00_vh_clean_2.labels.ply", *mesh, colors, labels).ok());
  auto agreeing = scan.import();
  REQUIRE(agreeing);
  CHECK_FALSE(any_contains(agreeing->warnings, "labels.ply"));
  labels[2] = 50;
  REQUIRE(format::write_labelled_ply(scan.folder / "scene0001_00_vh_clean_2.labels.ply", *mesh, colors, labels).ok());
  auto disagreeing = scan.import();
  REQUIRE(disagreeing);
  CHECK_MESSAGE(any_contains(disagreeing->warnings, "labels.ply: 1 of 16 vertices disagree", "vertex 2 has 50"), joined(disagreeing->warnings));
}

TEST_CASE("IO-11: malformed files are errors naming the file and the position") {
  SUBCASE("broken JSON names the byte") {
    HandmadeScan scan(group_json(0, "chair", "[0]", 0));
    scan.write("scene0001_00_vh_clean_2.0.010000.segs.json", R"({"params":{},"segIndices":[0,0,)");
    auto r = scan.import();
    REQUIRE_FALSE(r);
    CHECK(r.error().code == ErrorCode::corrupt_data);
    CHECK_MESSAGE(r.error().what().find("segs.json: byte ") != std::string::npos, r.error().what());
  }
  SUBCASE("segIndices of another length than the mesh") {
    HandmadeScan scan(group_json(0, "chair", "[0]", 0), "{}", "scene0001_00", "[0,0,0]");
    auto r = scan.import();
    REQUIRE_FALSE(r);
    CHECK_MESSAGE(r.error().what().find("segs.json: segIndices: has 3 entries, but scene0001_00_vh_clean_2.ply has 16") != std::string::npos,
                  r.error().what());
  }
  SUBCASE("a segment id that segs.json does not have") {
    HandmadeScan scan(group_json(0, "chair", "[0,5]", 0));
    auto r = scan.import();
    REQUIRE_FALSE(r);
    CHECK_MESSAGE(r.error().what().find("aggregation.json: segGroups[0].segments[1]: names segment 5") != std::string::npos, r.error().what());
  }
  SUBCASE("a value of the wrong type") {
    HandmadeScan scan(R"({"id":0,"segments":[0,{"x":1}],"label":"chair"})");
    auto r = scan.import();
    REQUIRE_FALSE(r);
    CHECK_MESSAGE(r.error().what().find("segGroups[0].segments[1]: is object") != std::string::npos, r.error().what());
  }
  SUBCASE("a truncated mesh") {
    HandmadeScan scan(group_json(0, "chair", "[0]", 0));
    const auto mesh = scan.folder / "scene0001_00_vh_clean_2.ply";
    const auto bytes = *format::read_file(mesh);
    std::ofstream(mesh, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 30);
    auto r = scan.import();
    REQUIRE_FALSE(r);
    CHECK(r.error().code == ErrorCode::corrupt_data);
    CHECK_MESSAGE(r.error().what().find("scene0001_00_vh_clean_2.ply") != std::string::npos, r.error().what());
    CHECK(r.error().what().find("offset") != std::string::npos);
  }
  SUBCASE("a truncated labels.ply") {
    HandmadeScan scan(group_json(0, "chair", "[0]", 0));
    std::vector<std::uint32_t> labels(16, 0);
    std::vector<model::Rgb8> colors(16, model::Rgb8{0, 0, 0});
    const auto path = scan.folder / "scene0001_00_vh_clean_2.labels.ply";
    REQUIRE(format::write_labelled_ply(path, *testing::grid_mesh(4, 4), colors, labels).ok());
    const auto bytes = *format::read_file(path);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 500);
    auto r = scan.import();
    REQUIRE_FALSE(r);
    CHECK_MESSAGE(r.error().what().find("labels.ply: element 'vertex' declares 16 rows") != std::string::npos, r.error().what());
    CHECK(r.error().what().find("byte offset") != std::string::npos);
  }
}

TEST_CASE("IO-1: a folder without its mesh or over-segmentation is an error naming what is missing") {
  testing::TempDir dir;
  auto r = format::read_scannet_scene(dir.path(), {});
  REQUIRE_FALSE(r);
  CHECK(r.error().what().find("_vh_clean_2.ply") != std::string::npos);
  REQUIRE(format::write_ply(dir.path() / "s_vh_clean_2.ply", *testing::grid_mesh(2, 2)).ok());
  r = format::read_scannet_scene(dir.path(), {});
  REQUIRE_FALSE(r);
  CHECK(r.error().what().find("segs.json") != std::string::npos);
  CHECK_FALSE(format::read_scannet_scene(dir.path() / "absent", {}));
}

TEST_CASE("IO-25: export refuses a non-empty folder without overwrite, and leaves it as it was") {
  const auto doc = testing::segmented_grid(8, 8, 2, 2).current();
  testing::TempDir dir;
  std::filesystem::create_directories(dir.path() / "x");
  std::ofstream(dir.path() / "x" / "keep.txt") << "mine";
  auto r = format::write_scannet_scene(dir.path() / "x", doc, {});
  REQUIRE_FALSE(r);
  CHECK(*format::read_file(dir.path() / "x" / "keep.txt") == "mine");
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 1);  // no staging folder left
  format::ScannetExportOptions o;
  o.overwrite = true;
  REQUIRE(format::write_scannet_scene(dir.path() / "x", doc, o));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "x" / "keep.txt"));
}

TEST_CASE("IO-24: frames with masks export 16-bit label and 8-bit instance PNGs (objectId + 1, 0 = none), and import back") {
  auto history = testing::segmented_grid(16, 12, 4, 2, 1);
  const auto& doc0 = history.current();
  const auto frame = doc0.frames().front();
  // Label one region and paint the whole mask with it.
  const model::RegionId labelled = doc0.region_ids_sorted().front();
  REQUIRE(history.edit(testing::meta("mask"), [&](ops::ChangeBuilder& b) -> Status {
    auto chair = b.create_label("office chair", {1, 2, 3}, 5, 2);
    if (!chair) return chair.error();
    SM_TRY(b.set_region_label(labelled, *chair));
    return b.set_mask(frame.id, model::Mask::filled(frame.intrinsics.width, frame.intrinsics.height, labelled));
  }));
  testing::TempDir dir;
  auto r = format::write_scannet_scene(dir.path() / "x", history.current(), {});
  REQUIRE_MESSAGE(r, testing::error_text(r));
  CHECK(r->frames == 1);
  auto label = format::read_png16(dir.path() / "x" / "label" / "0.png");
  auto instance = format::read_png8(dir.path() / "x" / "instance" / "0.png");
  REQUIRE(label);
  REQUIRE(instance);
  CHECK(label->pixels.front() == 2);     // the label's ScanNet id
  CHECK(instance->pixels.front() == 1);  // objectId 0 + 1
  CHECK(r->poses == 1);
  // Poses, camera and masks come back (IO-13); unlabelled regions are one per supervertex after
  // the round trip, so compare with a document whose regions are labelled.
  auto back = format::read_scannet_scene(dir.path() / "x", {});
  REQUIRE_MESSAGE(back, testing::error_text(back));
  const auto shape = testing::shape_of(document_of(std::move(*back)));
  const auto original = testing::shape_of(history.current());
  CHECK(shape.cameras == original.cameras);
  REQUIRE(shape.masks.size() == 1);
  const auto& pixels = shape.masks.at(0);
  CHECK(std::all_of(pixels.begin(), pixels.end(), [&](std::int64_t r) { return r >= 0 && shape.label_of_region[static_cast<std::size_t>(r)] == "office chair"; }));
}

TEST_CASE("IO-12: the real scene0000_00 exports back its segments, segGroups (as sets) and per-vertex labels") {
  const auto dir = testing::shared_data_dir() / "scannet" / "scene0000_00";
  if (!std::filesystem::exists(dir / "scene0000_00.aggregation.json")) {
    MESSAGE("skipped: ../shared/data/scannet/scene0000_00 is absent");
    return;
  }
  auto table = format::read_label_table(dir / "scannet-labels.combined.tsv");
  REQUIRE(table);
  auto imported = format::read_scannet_scene(dir, {&*table, true});
  REQUIRE_MESSAGE(imported, testing::error_text(imported));
  // scene0000_00's labels.ply holds the v1 map's ids; 'dishrack' is in no label map.
  CHECK(any_contains(imported->warnings, "labels.ply: vertex labels are the label map's ids"));
  CHECK(any_contains(imported->warnings, "'dishrack' is not in the label table"));
  const auto doc = document_of(std::move(*imported));
  CHECK(doc.supervertex_count() == 668);
  testing::TempDir out;
  format::ScannetExportOptions o;
  o.table = &*table;
  REQUIRE(format::write_scannet_scene(out.path() / "x", doc, o));

  auto segs_in = format::read_scannet_segs(dir / "scene0000_00_vh_clean_2.0.010000.segs.json");
  auto segs_out = format::read_scannet_segs(out.path() / "x" / "scene0000_00_vh_clean_2.0.010000.segs.json");
  REQUIRE(segs_in);
  REQUIRE(segs_out);
  CHECK(segs_in->seg_indices == segs_out->seg_indices);
  const auto group_set = [](const format::ScannetAggregation& a) {
    std::set<std::pair<std::string, std::vector<std::int64_t>>> out;
    for (auto g : a.groups) {
      std::sort(g.segments.begin(), g.segments.end());
      out.emplace(g.label, g.segments);
    }
    return out;
  };
  auto agg_in = format::read_scannet_aggregation(dir / "scene0000_00.aggregation.json");
  auto agg_out = format::read_scannet_aggregation(out.path() / "x" / "scene0000_00.aggregation.json");
  REQUIRE(agg_in);
  REQUIRE(agg_out);
  CHECK(group_set(*agg_in) == group_set(*agg_out));
  auto labels_in = format::read_ply_vertex_labels(dir / "scene0000_00_vh_clean_2.labels.ply");
  auto labels_out = format::read_ply_vertex_labels(out.path() / "x" / "scene0000_00_vh_clean_2.labels.ply");
  REQUIRE(labels_in);
  REQUIRE(labels_out);
  CHECK(*labels_in == *labels_out);
}

TEST_CASE("IO-9: the public Segmentator's real output (numbers, sceneId with '/') imports over the real mesh") {
  const auto data = testing::shared_data_dir() / "scannet";
  const auto mesh = data / "scene0000_00" / "scene0000_00_vh_clean_2.ply";
  const auto segs = data / "segmentator-reference" / "scene0000_00_vh_clean_2.0.010000.segs.json";
  if (!std::filesystem::exists(mesh) || !std::filesystem::exists(segs)) {
    MESSAGE("skipped: ../shared/data/scannet is absent");
    return;
  }
  testing::TempDir dir;
  const auto scan = dir.path() / "scene0000_00";
  std::filesystem::create_directories(scan);
  std::filesystem::create_symlink(mesh, scan / mesh.filename());
  std::filesystem::create_symlink(segs, scan / segs.filename());
  auto imported = format::read_scannet_scene(scan, {});
  REQUIRE_MESSAGE(imported, testing::error_text(imported));
  CHECK(imported->annotation.source_ids.size() == 667);
  CHECK(any_contains(imported->warnings, "params: values are numbers"));
  CHECK(any_contains(imported->warnings, "sceneId: '/scannet_scene0000_00_vh_clean_2'", "read as 'scene0000_00'"));
  CHECK(any_contains(imported->warnings, "no scene0000_00.aggregation.json", "unlabelled region"));
  CHECK(document_of(std::move(*imported)).region_count() == 667);
}
