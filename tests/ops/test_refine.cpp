// Refinement commands (spec/refine.md): merge, extract, split, label, strokes, and the simulated
// annotator, on generated scenes segmented by the real pipeline.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <set>

#include "ops/effort.hpp"
#include "ops/generate.hpp"
#include "ops/label_set.hpp"
#include "ops/refine.hpp"
#include "ops/segment.hpp"
#include "ops/stroke.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using testing::meta;

namespace {

struct Segmented {
  ops::GenerateRequest request;
  ops::GeneratedScene scene;
  ops::History history{model::Document(testing::grid_mesh(2, 2))};
  ops::History truth{model::Document(testing::grid_mesh(2, 2))};
};

Segmented segmented_scene(std::uint64_t seed, std::size_t vertices = 30000) {
  Segmented s;
  s.request.scene.seed = seed;
  s.request.scene.target_vertices = vertices;
  s.request.frames.count = 0;
  auto scene = ops::generate(s.request);
  REQUIRE(scene);
  s.scene = std::move(*scene);
  s.history = ops::scene_document(s.scene, s.request);
  s.truth = ops::ground_truth_document(s.scene, s.request);
  auto done = s.history.edit(meta("Segment"), [](ops::ChangeBuilder& b) -> Status {
    auto r = ops::segment(b, ops::SegmentRequest{});
    return r ? Status{} : Status{r.error()};
  });
  REQUIRE(done);
  return s;
}

// The region holding the most supervertices.
model::RegionId largest_region(const model::Document& doc) {
  model::RegionId best = model::RegionId::none;
  std::size_t size = 0;
  for (const auto id : doc.region_ids_sorted())
    if (doc.region(id)->supervertices.size() > size) best = id, size = doc.region(id)->supervertices.size();
  return best;
}

std::vector<model::SupervertexIndex> sorted_members(const model::Document& doc, model::RegionId id) {
  std::vector<model::SupervertexIndex> m(doc.region(id)->supervertices.begin(), doc.region(id)->supervertices.end());
  std::sort(m.begin(), m.end());
  return m;
}

// `edit` fails with a message containing `fragment` and the document is exactly as before.
void check_refused(ops::History& h, const std::function<Status(ops::ChangeBuilder&)>& edit, const std::string& fragment) {
  const auto before = h.current().content_hash();
  const auto changes = h.changes().size();
  auto done = h.edit(meta("refused"), edit);
  REQUIRE_FALSE(done);
  CHECK_MESSAGE(done.error().what().find(fragment) != std::string::npos, done.error().what());
  CHECK(h.current().content_hash() == before);
  CHECK(h.changes().size() == changes);
}

}  // namespace

TEST_CASE("REF-12: split always separates the stroke ends and changes nothing outside the region") {
  auto s = segmented_scene(3);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const auto& doc = s.history.current();
    const auto region = largest_region(doc);
    const auto members = sorted_members(doc, region);
    REQUIRE(members.size() >= 2);
    std::uniform_int_distribution<std::size_t> pick(0, members.size() - 1);
    const auto a = members[pick(rng)];
    auto b = members[pick(rng)];
    if (a == b) b = members[(std::find(members.begin(), members.end(), a) - members.begin() + 1) % members.size()];
    const std::vector<model::RegionId> before(doc.region_of_supervertex().begin(), doc.region_of_supervertex().end());
    const auto segmentation_hash = doc.segmentation()->content_hash();
    ops::SplitReport report;
    auto done = s.history.edit(meta("Split"), [&](ops::ChangeBuilder& builder) -> Status {
      auto r = ops::split_region(builder, {a, b});
      if (!r) return r.error();
      report = *r;
      return {};
    });
    REQUIRE_MESSAGE(done, testing::error_text(done));
    const auto& after = s.history.current();
    CHECK(after.region_of(a) != after.region_of(b));
    CHECK(after.region_of(a) == region);  // the part of the first end keeps the id
    CHECK_FALSE(report.created.empty());
    CHECK(after.segmentation()->content_hash() == segmentation_hash);
    for (std::size_t sv = 0; sv < before.size(); ++sv)
      if (before[sv] != region) CHECK(after.region_of(static_cast<model::SupervertexIndex>(sv)) == before[sv]);
    CHECK(after.check_invariants().ok());
  }
}

TEST_CASE("REF-11: extract takes supervertices out of one region and never changes the supervertices") {
  auto s = segmented_scene(4);
  const auto& doc = s.history.current();
  const auto region = largest_region(doc);
  const auto members = sorted_members(doc, region);
  const auto segmentation = doc.segmentation();
  model::RegionId created = model::RegionId::none;
  REQUIRE(s.history.edit(meta("Extract"), [&](ops::ChangeBuilder& b) -> Status {
    auto id = ops::extract_supervertices(b, std::vector<model::SupervertexIndex>{members[0], members[1]});
    if (!id) return id.error();
    created = *id;
    return {};
  }));
  const auto& after = s.history.current();
  CHECK(after.segmentation() == segmentation);  // the very same immutable object
  CHECK(after.region_of(members[0]) == created);
  CHECK(after.region_of(members[1]) == created);
  CHECK(after.region_of(members[2]) == region);
  CHECK(after.region(created)->annotation == after.region(region)->annotation);

  // Refused: from two regions, the whole region, nothing, out of range.
  const auto other = sorted_members(after, largest_region(after));
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::extract_supervertices(b, std::vector<model::SupervertexIndex>{members[0], members[2]});
    return r ? Status{} : Status{r.error()};
  }, "more than one region");
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::extract_supervertices(b, other);
    return r ? Status{} : Status{r.error()};
  }, "would leave it empty");
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::extract_supervertices(b, std::vector<model::SupervertexIndex>{});
    return r ? Status{} : Status{r.error()};
  }, "no supervertices");
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::extract_supervertices(b, std::vector<model::SupervertexIndex>{1u << 30});
    return r ? Status{} : Status{r.error()};
  }, "out of range");
}

TEST_CASE("REF-10: merge keeps the first region's id and the first label, and refuses fewer than two regions") {
  auto s = segmented_scene(5);
  const auto ids = s.history.current().region_ids_sorted();
  REQUIRE(ids.size() >= 3);
  model::LabelId chair = model::LabelId::none;
  REQUIRE(s.history.edit(meta("Label"), [&](ops::ChangeBuilder& b) -> Status {
    auto id = ops::create_label(b, {"chair", std::nullopt, 5, std::nullopt});
    if (!id) return id.error();
    chair = *id;
    return ops::label_region(b, ids[2], chair, "chair 1");
  }));
  const auto vertices = s.history.current().region(ids[0])->vertex_count + s.history.current().region(ids[1])->vertex_count +
                        s.history.current().region(ids[2])->vertex_count;
  REQUIRE(s.history.edit(meta("Merge"), [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::merge_regions(b, std::vector{ids[0], ids[1], ids[2], ids[1]});
    return r ? Status{} : Status{r.error()};
  }));
  const auto& doc = s.history.current();
  CHECK(doc.has_region(ids[0]));
  CHECK_FALSE(doc.has_region(ids[1]));
  CHECK_FALSE(doc.has_region(ids[2]));
  CHECK(doc.region(ids[0])->vertex_count == vertices);
  CHECK(doc.region(ids[0])->annotation.label == chair);
  CHECK(doc.region(ids[0])->annotation.note == "chair 1");

  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::merge_regions(b, std::vector{ids[0]});
    return r ? Status{} : Status{r.error()};
  }, "at least two");
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::merge_regions(b, std::vector{ids[0], ids[1]});
    return r ? Status{} : Status{r.error()};
  }, "unknown region");
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    return ops::label_region(b, ids[0], model::LabelId{12345});
  }, "unknown label");
  // Undo restores all three.
  REQUIRE(s.history.undo(meta("Undo")));
  CHECK(s.history.current().has_region(ids[1]));
  CHECK(s.history.current().has_region(ids[2]));
}

TEST_CASE("REF-12: a split of a region of one supervertex, or with both ends on one supervertex, is refused") {
  auto s = segmented_scene(6);
  const auto& doc = s.history.current();
  model::SupervertexIndex lone = 0;
  bool found = false;
  for (const auto id : doc.region_ids_sorted())
    if (doc.region(id)->supervertices.size() == 1) lone = doc.region(id)->supervertices[0], found = true;
  REQUIRE(found);
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::split_region(b, {lone, lone});
    return r ? Status{} : Status{r.error()};
  }, "one supervertex");
  const auto members = sorted_members(doc, largest_region(doc));
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::split_region(b, {members[0], lone});
    return r ? Status{} : Status{r.error()};
  }, "not in region");
  check_refused(s.history, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::split_region(b, {members[0], members[1], -1.0});
    return r ? Status{} : Status{r.error()};
  }, "gamma");
}

TEST_CASE("REF-1/REF-2: strokes pick vertices by id, by nearest point, and by screen pixel through the render camera") {
  auto s = segmented_scene(7, 20000);
  const auto& doc = s.history.current();
  const auto p = doc.mesh().positions();
  // A 3D stroke through three vertices picks exactly them.
  ops::PointStroke points{{p[10], p[5000], p[12345]}};
  auto picked = ops::stroke_vertices(doc, ops::Stroke{points});
  REQUIRE(picked);
  for (std::size_t k = 0; k < 3; ++k) CHECK((p[(*picked)[k]] - points.points[k]).norm() == doctest::Approx(0.0));
  // A screen stroke: the centre of an iso view hits the room; a vertex picked there lies where
  // that pixel's ray meets the surface, so it projects back near the pixel.
  ops::ScreenStroke screen{ops::RenderView{}, 320, 240, {{160.0f, 120.0f}, {170.0f, 125.0f}}};
  auto on_screen = ops::stroke_vertices(doc, ops::Stroke{screen});
  REQUIRE_MESSAGE(on_screen, testing::error_text(on_screen));
  auto camera = ops::view_camera(doc, screen.view, 320, 240);
  REQUIRE(camera);
  for (std::size_t k = 0; k < 2; ++k) {
    const Eigen::Vector4d x = camera->camera.world_to_camera * p[(*on_screen)[k]].cast<double>().homogeneous();
    const double u = camera->camera.fx * x.x() / x.z() + camera->camera.cx, v = camera->camera.fy * x.y() / x.z() + camera->camera.cy;
    CHECK(std::abs(u - screen.points[k].x()) < 4.0);
    CHECK(std::abs(v - screen.points[k].y()) < 4.0);
  }
  // Bad strokes.
  CHECK(testing::error_text(ops::stroke_vertices(doc, ops::Stroke{ops::VertexStroke{}})).find("empty") != std::string::npos);
  CHECK(testing::error_text(ops::stroke_vertices(doc, ops::Stroke{ops::VertexStroke{{1u << 30}}})).find("out of range") !=
        std::string::npos);
  CHECK(testing::error_text(ops::stroke_vertices(doc, ops::Stroke{ops::ScreenStroke{ops::RenderView{}, 320, 240, {{400.0f, 10.0f}}}}))
            .find("outside") != std::string::npos);
  // The iso view's top-left corner shows sky: no surface there.
  CHECK(testing::error_text(ops::stroke_vertices(doc, ops::Stroke{ops::ScreenStroke{ops::RenderView{}, 320, 240, {{0.0f, 0.0f}}}}))
            .find("hits no surface") != std::string::npos);
  // Regions under a stroke come in stroke order, each once.
  auto regions = ops::stroke_regions(doc, ops::Stroke{ops::VertexStroke{{10, 10, 5000, 10}}});
  REQUIRE(regions);
  CHECK(regions->front() == doc.region_of_vertex(10));
  CHECK(std::set<model::RegionId>(regions->begin(), regions->end()).size() == regions->size());
}

TEST_CASE("REF-32: importing a label set creates what is missing, updates classes, reports duplicates") {
  auto s = segmented_scene(8, 10000);
  const std::vector<ops::LabelSpec> specs{{"chair", std::nullopt, 5, 2}, {"table", std::nullopt, 7, std::nullopt},
                                          {"chair", std::nullopt, 6, 3}};
  ops::LabelImport first;
  REQUIRE(s.history.edit(meta("Labels"), [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::import_labels(b, specs);
    if (!r) return r.error();
    first = *r;
    return {};
  }));
  CHECK(first.created == 2);
  CHECK(first.duplicates == std::vector<std::string>{"chair"});
  const auto* chair = s.history.current().label_by_name("chair");
  REQUIRE(chair);
  CHECK(chair->nyu40_id == 5);
  CHECK(chair->color == ops::default_label_color("chair", 5));
  const std::vector<ops::LabelSpec> again{{"chair", std::nullopt, 5, 4}, {"table", std::nullopt, 7, std::nullopt}};
  ops::LabelImport second;
  REQUIRE(s.history.edit(meta("Labels again"), [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::import_labels(b, again);
    if (!r) return r.error();
    second = *r;
    return {};
  }));
  CHECK(second.created == 0);
  CHECK(second.updated == 1);
  CHECK(second.unchanged == 1);
  CHECK(s.history.current().label_by_name("chair")->scannet_id == 4);
  CHECK(testing::error_text(ops::find_label(s.history.current(), "sofa")).find("unknown label") != std::string::npos);
}

TEST_CASE("REF-40: the simulated annotator reaches the best OCE the supervertices allow, 0 on a truth drawn on them") {
  auto s = segmented_scene(9, 30000);
  const auto& doc = s.history.current();
  auto effort = ops::simulate_annotation(doc, s.truth.current());
  REQUIRE_MESSAGE(effort, testing::error_text(effort));
  MESSAGE(effort->commands() << " commands: " << effort->splits << " splits, " << effort->extracts << " extracts, "
                             << effort->merges << " merges, " << effort->labellings << " labellings; OCE "
                             << effort->oce_before << " -> " << effort->oce_after << " (reachable " << effort->oce_reachable << ")");
  CHECK(effort->oce_after == doctest::Approx(effort->oce_reachable).epsilon(1e-12));
  CHECK(effort->oce_after < effort->oce_before);
  CHECK(effort->merges > 0);
  CHECK(effort->labellings > 0);

  // A truth drawn on the supervertices (as the paper's and ScanNet's annotators drew theirs):
  // each supervertex assigned whole to its majority object. The annotator must reach OCE 0.
  ops::History aligned(doc, ops::UuidGenerator(3));
  const auto& truth = s.truth.current();
  REQUIRE(aligned.edit(meta("Truth on supervertices"), [&](ops::ChangeBuilder& b) -> Status {
    std::map<model::RegionId, std::map<model::RegionId, std::size_t>> votes;  // truth object → its regions here
    std::map<model::RegionId, model::RegionId> region_of_object;
    std::vector<model::RegionId> object_of_sv(doc.supervertex_count());
    for (std::size_t sv = 0; sv < doc.supervertex_count(); ++sv) {
      std::map<model::RegionId, std::size_t> count;
      for (const auto v : doc.segmentation()->vertices_of(static_cast<model::SupervertexIndex>(sv))) ++count[truth.region_of_vertex(v)];
      object_of_sv[sv] = std::max_element(count.begin(), count.end(), [](const auto& x, const auto& y) { return x.second < y.second; })->first;
    }
    for (std::size_t sv = 0; sv < doc.supervertex_count(); ++sv) {
      const auto object = object_of_sv[sv];
      if (!region_of_object.contains(object)) {
        auto id = b.create_region();
        if (!id) return id.error();
        region_of_object[object] = *id;
      }
      const model::SupervertexIndex one = static_cast<model::SupervertexIndex>(sv);
      SM_TRY(b.assign(std::span(&one, 1), region_of_object[object]));
    }
    for (const auto id : b.document().region_ids_sorted())
      if (b.document().region(id)->supervertices.empty()) SM_TRY(b.delete_region(id));
    return {};
  }));
  // Its regions carry no labels: counted as objects (SEG-35), not void.
  auto exact = ops::simulate_annotation(doc, aligned.current(), ops::Unlabelled::object);
  REQUIRE_MESSAGE(exact, testing::error_text(exact));
  CHECK(exact->oce_reachable == 0.0);
  CHECK(exact->oce_after == 0.0);
  CHECK(exact->regions_after == aligned.current().region_count());
}
