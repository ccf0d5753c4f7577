// The failure figures of SEG-36 (merged-object regions, crossing share) and the segmentation
// defaults judged by them: on generated rooms whose furniture is pushed together (GEO-3b: chairs
// welded to their table) and on the real scan scene0000_00 against its void-aware annotation
// (SEG-35), skipped cleanly when ../shared/data is absent.
#include <doctest/doctest.h>

#include <set>

#include "algorithms/graph_segmentation.hpp"
#include "algorithms/oce.hpp"
#include "algorithms/mrf_grouping.hpp"
#include "algorithms/scene_generator.hpp"
#include "algorithms/segmentation_quality.hpp"
#include "ops/segment.hpp"
#include "tests/support/real_scan.hpp"

using namespace sm;
using namespace sm::algo;
using Colors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {

SegmentationFigures default_figures(const PositionsView& p, const FacesView& f, const ColorsView& c,
                                    std::span<const std::int32_t> truth, std::uint32_t& supervertices, std::uint32_t& regions) {
  const ops::SegmentRequest defaults;
  const auto g = graph_segmentation(p, f, c, defaults.graph);
  const auto r = mrf_grouping(f, g.normals, c, g.supervertex, g.supervertex_count, defaults.mrf);
  REQUIRE(r.error.empty());
  supervertices = g.supervertex_count;
  regions = r.region_count;
  return segmentation_figures(truth, g.supervertex, r.region);
}

std::string pairs(const SegmentationFigures& q) {
  std::string out;
  for (const auto& m : q.merged_regions) {
    out += " [";
    for (const auto o : m.objects) out += " " + std::to_string(o);
    out += " ]";
  }
  return out;
}

}  // namespace

TEST_CASE("SEG-36: merged-object segments and the crossing share on a small example") {
  // Objects 0 (400 elements), 1 (400), 2 (100, too small to count), void (−1).
  std::vector<std::int32_t> truth;
  std::vector<std::uint32_t> seg;
  auto add = [&](std::int32_t object, std::uint32_t segment, int n) {
    for (int i = 0; i < n; ++i) truth.push_back(object), seg.push_back(segment);
  };
  add(0, 0, 300);
  add(1, 0, 100);  // 25 % of object 1 in segment 0: merged with 0
  add(1, 1, 300);
  add(0, 1, 100);  // 25 % of object 0 in segment 1: merged too
  add(2, 2, 50);
  add(0, 2, 50);   // object 2 is too small to count; 12.5 % of object 0: below 20 %
  add(-1, 2, 500); // void counts nowhere
  const auto merged = merged_object_segments(truth, seg);
  REQUIRE(merged.size() == 2);
  CHECK(merged[0].segment == 0);
  CHECK(merged[0].objects == std::vector<std::int32_t>{0, 1});
  CHECK(merged[1].objects == std::vector<std::int32_t>{0, 1});
  CHECK(merged_object_segments(truth, seg, {300, 0.3}).empty());
  // Outside the majority: 100 + 100 + 50 of the 900 counted elements.
  CHECK(outside_majority_share(truth, seg) == doctest::Approx(250.0 / 900.0));
  CHECK(outside_majority_share(std::vector<std::int32_t>(4, -1), std::vector<std::uint32_t>(4, 0)) == 0.0);
}

namespace {

// Pairs (chair, table) of instances that share a mesh edge: welded into one connected surface.
std::size_t welded_chairs(const SceneResult& room) {
  std::set<std::pair<std::int32_t, std::int32_t>> pairs;
  for (Eigen::Index f = 0; f < room.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const std::int32_t a = room.instance_of_vertex(room.faces(f, c)), b = room.instance_of_vertex(room.faces(f, (c + 1) % 3));
      if (a == b) continue;
      const auto& ca = room.instances[static_cast<std::size_t>(a)].category;
      const auto& cb = room.instances[static_cast<std::size_t>(b)].category;
      if (ca == "chair" && cb == "table") pairs.insert({a, b});
      if (cb == "chair" && ca == "table") pairs.insert({b, a});
    }
  return pairs.size();
}

}  // namespace

TEST_CASE("GEO-3b: with pushed_together, chairs pushed in at the table are welded to it, without, the scene is unchanged") {
  SceneOptions o;
  o.seed = 2;
  o.target_vertices = 60'000;
  const auto plain = generate_scene(o);
  o.pushed_together = true;
  const auto pushed = generate_scene(o);
  MESSAGE("chairs welded to a table: " << welded_chairs(plain) << " apart, " << welded_chairs(pushed) << " pushed together");
  CHECK(welded_chairs(pushed) >= 2);
  CHECK(welded_chairs(pushed) > welded_chairs(plain));
  o.pushed_together = false;
  const auto again = generate_scene(o);
  CHECK(again.positions == plain.positions);  // the pushes draw from their own stream
}

// SEG-36 SEG-37 SEG-38 on generated rooms with real-scan defects (furniture pushed together,
// noise): the defaults leave at most 3 regions holding two objects, and regions score a lower OCE
// than the supervertices (boundary tolerance 1, SEG-34: the generator's truth is geometric).
// Measured (200k, seeds 2 and 3 pushed; spec/segmentation.md SEG-39): merged 1 and 0; region OCE
// 0.331 / 0.366 against supervertex OCE 0.368 / 0.426 (tolerance 0: 0.396 / 0.428 against
// 0.438 / 0.490).
TEST_CASE("SEG-39: on generated rooms with furniture pushed together, the defaults keep objects apart and regions beat supervertices") {
  for (const std::uint64_t seed : {2u, 3u}) {
    SceneOptions o;
    o.seed = seed;
    o.target_vertices = 200'000;
    o.position_noise = 0.001;
    o.pushed_together = true;
    const auto room = generate_scene(o);
    const std::span<const std::array<std::uint32_t, 3>> faces(
        reinterpret_cast<const std::array<std::uint32_t, 3>*>(room.faces.data()), static_cast<std::size_t>(room.faces.rows()));
    const std::span<const std::int32_t> instances(room.instance_of_vertex.data(), static_cast<std::size_t>(room.instance_of_vertex.size()));
    std::uint32_t supervertices = 0, regions = 0;
    const auto exact = default_figures(room.positions, room.faces, room.colors, instances, supervertices, regions);
    const auto tolerant = default_figures(room.positions, room.faces, room.colors, without_label_boundaries(instances, faces, 1),
                                          supervertices, regions);
    MESSAGE("seed " << seed << ": " << supervertices << " supervertices, " << regions << " regions; OCE r0 "
                    << exact.supervertex_oce << " -> " << exact.region_oce << ", r1 " << tolerant.supervertex_oce << " -> "
                    << tolerant.region_oce << "; merged " << exact.merged_regions.size() << pairs(exact) << "; crossing "
                    << exact.crossing_share);
    CHECK(exact.merged_regions.size() <= 3);
    CHECK(tolerant.region_oce <= tolerant.supervertex_oce);
    CHECK(exact.crossing_share <= 0.03);
  }
}

// The three targets on the real scan (skipped without ../shared/data). Measured
// (SEG-39): 935 supervertices → 377 regions, OCE 0.900 → 0.854, 1 merged region, 2.32 % of the
// labelled vertices outside their supervertex's object; the paper's literal defaults gave 12,
// 0.807 → 0.854 and 7.49 %.
TEST_CASE("SEG-39: on scene0000_00 the defaults keep labelled objects apart, regions beat supervertices, few vertices cross") {
  const auto scan = testing::load_scene0000_00();
  if (!scan) {
    MESSAGE("skipped: ../shared/data/scannet is absent");
    return;
  }
  const auto nv = static_cast<Eigen::Index>(scan->mesh->vertex_count());
  const Colors c = Eigen::Map<const Colors>(scan->mesh->colors()[0].data(), nv, 3);
  std::uint32_t supervertices = 0, regions = 0;
  const auto q = default_figures(scan->mesh->position_matrix(), scan->mesh->face_matrix(), c, scan->truth, supervertices, regions);
  MESSAGE(supervertices << " supervertices, " << regions << " regions; OCE " << q.supervertex_oce << " -> " << q.region_oce
                        << "; merged " << q.merged_regions.size() << pairs(q) << "; crossing " << q.crossing_share);
  CHECK(scan->objects == 55);
  CHECK(q.merged_regions.size() <= 3);
  CHECK(q.region_oce <= q.supervertex_oce);
  CHECK(q.crossing_share <= 0.03);
}
