#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <set>

#include "algorithms/graph_segmentation.hpp"
#include "algorithms/mrf_grouping.hpp"
#include "algorithms/oce.hpp"
#include "tests/support/shared_data.hpp"
#include "algorithms/scene_generator.hpp"
#include "format/mesh_io.hpp"

using namespace sm::algo;
using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Colors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {

// An n × n grid over [0, 1]² (z = 0), supervertices block × block squares, colours from `paint`
// plus Gaussian noise.
struct Patchwork {
  Positions p;
  Faces f;
  Colors c;
  NormalsMatrix n;
  std::vector<std::uint32_t> sv;
  std::uint32_t count = 0;
  int blocks = 0;  // per side
};

template <typename Paint>
Patchwork patchwork(int n, int block, Paint paint, float color_noise = 6.0f, std::uint64_t seed = 1) {
  Patchwork w;
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  std::normal_distribution<float> noise(0.0f, color_noise);
  w.p.resize(n * n, 3);
  w.c.resize(n * n, 3);
  w.n.resize(n * n, 3);
  w.blocks = n / block;
  w.sv.resize(static_cast<std::size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int v = y * n + x;
      w.p.row(v) << static_cast<float>(x) / (n - 1), static_cast<float>(y) / (n - 1), 0.0f;
      w.n.row(v) << 0, 0, 1;
      const Eigen::Vector3f rgb = paint(x / block, y / block);
      for (int k = 0; k < 3; ++k) w.c(v, k) = static_cast<std::uint8_t>(std::clamp(rgb(k) + noise(rng), 0.0f, 255.0f));
      w.sv[v] = static_cast<std::uint32_t>((y / block) * w.blocks + x / block);
    }
  w.count = static_cast<std::uint32_t>(w.blocks * w.blocks);
  w.f.resize(2 * (n - 1) * (n - 1), 3);
  Eigen::Index k = 0;
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const auto v = static_cast<std::uint32_t>(y * n + x), un = static_cast<std::uint32_t>(n);
      w.f.row(k++) << v, v + 1, v + un;
      w.f.row(k++) << v + 1, v + un + 1, v + un;
    }
  return w;
}

const Eigen::Vector3f kRed(200, 40, 40), kGreen(40, 180, 60), kBlue(50, 60, 210);

std::filesystem::path data_root() { return sm::testing::shared_data_dir(); }

// Σ over singletons of the unaries, plus γ per adjacent pair (all labels different).
double initial_energy(const SupervertexGraph& g, std::uint32_t count, const MrfGroupingOptions& o) {
  auto block = [&](double sigma) {
    const double var = o.prior_strength * sigma * sigma / (1.0 + o.prior_strength);
    return 0.5 * (3.0 * std::log(2.0 * std::numbers::pi) + 3.0 * std::log(var));
  };
  const double edges = static_cast<double>(g.neighbour.size()) / 2.0;
  return count * (block(o.color_sigma) + block(o.normal_sigma)) + o.gamma * edges;
}

}  // namespace

TEST_CASE("SEG-20: MRF grouping recovers three coloured planar patches from an over-segmentation") {
  // 72 × 72 vertices, 6 × 6 blocks: 144 supervertices; patches of 4 block columns each.
  const auto w = patchwork(72, 6, [](int bx, int) { return bx < 4 ? kRed : bx < 8 ? kGreen : kBlue; });
  const auto r = mrf_grouping(w.f, w.n, w.c, w.sv, w.count, MrfGroupingOptions{});
  REQUIRE(r.error.empty());
  REQUIRE(r.region.size() == w.count);
  CHECK(r.region_count == 3);
  for (int by = 0; by < w.blocks; ++by)
    for (int bx = 0; bx < w.blocks; ++bx) {
      const std::uint32_t s = static_cast<std::uint32_t>(by * w.blocks + bx);
      CHECK(r.region[s] == r.region[static_cast<std::uint32_t>((bx / 4) * 4)]);  // same as its patch's first block
    }
  CHECK(r.region[0] != r.region[4]);
  CHECK(r.region[4] != r.region[8]);
  CHECK(r.region[0] != r.region[8]);
  CHECK(r.merges >= 141);
}

TEST_CASE("SEG-20: MRF grouping separates two perpendicular planes of the same colour by their normals") {
  Positions p;
  Faces f;
  // Floor (z = 0, normal +z) and wall (x = 1, normal −x), 30 × 30 vertices each, supervertices
  // of 5 × 5, every vertex the same grey.
  const int n = 30, b = 5;
  p.resize(2 * n * n, 3);
  std::vector<std::uint32_t> sv(2 * n * n);
  NormalsMatrix normals(2 * n * n, 3);
  for (int side = 0; side < 2; ++side)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int v = side * n * n + j * n + i;
        const float u = static_cast<float>(i) / (n - 1), t = static_cast<float>(j) / (n - 1);
        if (side == 0) {
          p.row(v) << u, t, 0.0f;
          normals.row(v) << 0, 0, 1;
        } else {
          p.row(v) << 1.0f, t, u + 1.0f / (n - 1);
          normals.row(v) << -1, 0, 0;
        }
        sv[v] = static_cast<std::uint32_t>(side * 36 + (j / b) * 6 + i / b);
      }
  // Faces of each side, plus a strip joining the floor's last column to the wall's first row.
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (int side = 0; side < 2; ++side)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i) {
        const auto v = static_cast<std::uint32_t>(side * n * n + j * n + i), un = static_cast<std::uint32_t>(n);
        tris.push_back({v, v + 1, v + un});
        tris.push_back({v + 1, v + un + 1, v + un});
      }
  for (int j = 0; j + 1 < n; ++j) {
    const auto a = static_cast<std::uint32_t>(j * n + n - 1), c = static_cast<std::uint32_t>(n * n + j * n);
    tris.push_back({a, c, a + n});
    tris.push_back({c, c + n, a + n});
  }
  f.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t k = 0; k < tris.size(); ++k) f.row(static_cast<Eigen::Index>(k)) << tris[k][0], tris[k][1], tris[k][2];
  Colors colors = Colors::Constant(p.rows(), 3, 128);
  const auto r = mrf_grouping(f, normals, colors, sv, 72, MrfGroupingOptions{});
  REQUIRE(r.error.empty());
  CHECK(r.region_count == 2);
  CHECK(r.region[0] != r.region[36]);
  for (std::uint32_t s = 0; s < 72; ++s) CHECK(r.region[s] == r.region[s < 36 ? 0 : 36]);
}

TEST_CASE("SEG-21: regions are dense, connected, numbered by their smallest supervertex, and the energy never rises") {
  const auto w = patchwork(60, 4, [](int bx, int by) {
    return (bx * 7 + by * 3) % 5 < 2 ? kRed : (bx + by) % 3 == 0 ? kGreen : kBlue;
  }, 20.0f);
  const auto graph = supervertex_adjacency(w.f, w.sv, w.count);
  const auto features = supervertex_features(w.n, w.c, w.sv, w.count);
  MrfGroupingOptions o;
  const auto r = mrf_grouping(features, graph, o);
  REQUIRE(r.error.empty());
  std::uint32_t next = 0;
  for (const auto region : r.region) {
    CHECK(region <= next);
    if (region == next) ++next;
  }
  CHECK(next == r.region_count);
  // Connected: within a region, a walk over same-region neighbours reaches every member.
  for (std::uint32_t reg = 0; reg < r.region_count; ++reg) {
    std::vector<std::uint32_t> members, stack;
    std::set<std::uint32_t> seen;
    for (std::uint32_t s = 0; s < w.count; ++s)
      if (r.region[s] == reg) members.push_back(s);
    stack.push_back(members.front());
    seen.insert(members.front());
    while (!stack.empty()) {
      const auto s = stack.back();
      stack.pop_back();
      for (auto e = graph.offsets[s]; e < graph.offsets[s + 1]; ++e)
        if (r.region[graph.neighbour[e]] == reg && seen.insert(graph.neighbour[e]).second) stack.push_back(graph.neighbour[e]);
    }
    CHECK(seen.size() == members.size());
  }
  CHECK(r.energy < initial_energy(graph, w.count, o));
  // Deterministic.
  const auto again = mrf_grouping(features, graph, o);
  CHECK(again.region == r.region);
  CHECK(again.energy == r.energy);
}

TEST_CASE("SEG-22: the supervertex graph counts the face sides each pair of adjacent supervertices shares") {
  // 4 × 4 vertices, supervertices = left and right halves (columns 0–1 and 2–3).
  const auto w = patchwork(4, 2, [](int, int) { return kRed; }, 0.0f);
  std::vector<std::uint32_t> halves(16);
  for (int v = 0; v < 16; ++v) halves[v] = (v % 4) < 2 ? 0 : 1;
  const auto g = supervertex_adjacency(w.f, halves, 2);
  REQUIRE(g.offsets == std::vector<std::uint32_t>{0, 1, 2});
  CHECK(g.neighbour == std::vector<std::uint32_t>{1, 0});
  // Between columns 1 and 2: 4 horizontal mesh edges (rows 0–3), the two of the inner rows on two
  // faces each, those of the first and last row on one: 6 face sides; 3 diagonals on two faces
  // each: 6. Together 12.
  CHECK(g.boundary == std::vector<std::uint32_t>{12, 12});
}

TEST_CASE("SEG-24: a split keeps the two stroke ends in different regions even where one region fits best") {
  // One uniform red patch: without the constraint everything is one region.
  const auto w = patchwork(48, 6, [](int, int) { return kRed; });
  MrfGroupingOptions o;
  const auto whole = mrf_grouping(w.f, w.n, w.c, w.sv, w.count, o);
  REQUIRE(whole.error.empty());
  CHECK(whole.region_count == 1);
  // Split on a subset (the left half of the blocks) with a small γ, ends at its two corners.
  for (std::uint32_t s = 0; s < w.count; ++s)
    if (s % 8 < 4) o.subset.push_back(s);
  o.gamma = 0.05;
  o.must_separate = std::array<std::uint32_t, 2>{0, 59};  // block (0, 0) and block (3, 7)
  REQUIRE(o.validate().empty());
  const auto split = mrf_grouping(w.f, w.n, w.c, w.sv, w.count, o);
  REQUIRE(split.error.empty());
  REQUIRE(split.region.size() == o.subset.size());
  const auto index = [&](std::uint32_t s) {
    return static_cast<std::size_t>(std::find(o.subset.begin(), o.subset.end(), s) - o.subset.begin());
  };
  CHECK(split.region[index(0)] != split.region[index(59)]);
  CHECK(split.region_count >= 2);
  CHECK(split.energy < 1e8);  // the 10⁹ penalty is never paid
  // Adjacent ends are separated too.
  o.must_separate = std::array<std::uint32_t, 2>{0, 1};
  const auto adjacent = mrf_grouping(w.f, w.n, w.c, w.sv, w.count, o);
  CHECK(adjacent.region[index(0)] != adjacent.region[index(1)]);
}

TEST_CASE("SEG-25: MRF options with γ < 0, non-positive sigmas or an inconsistent split are rejected") {
  MrfGroupingOptions o;
  CHECK(o.validate().empty());
  o.gamma = -0.1;
  CHECK(o.validate().find("gamma") != std::string::npos);
  o = {};
  o.color_sigma = 0;
  CHECK(!o.validate().empty());
  o = {};
  o.normal_sigma = -1;
  CHECK(!o.validate().empty());
  o = {};
  o.prior_strength = 0;
  CHECK(!o.validate().empty());
  o = {};
  o.must_separate = std::array<std::uint32_t, 2>{3, 3};
  CHECK(!o.validate().empty());
  o = {};
  o.subset = {1, 2, 2};
  CHECK(o.validate().find("twice") != std::string::npos);
  o = {};
  o.subset = {1, 2};
  o.must_separate = std::array<std::uint32_t, 2>{1, 5};
  CHECK(o.validate().find("subset") != std::string::npos);
  // Ids beyond the supervertex count are input errors of the run.
  const auto w = patchwork(12, 6, [](int, int) { return kRed; });
  o = {};
  o.subset = {0, 9};
  CHECK(!mrf_grouping(w.f, w.n, w.c, w.sv, w.count, o).error.empty());
  std::vector<std::uint32_t> bad = w.sv;
  bad[3] = 99;
  CHECK(!mrf_grouping(w.f, w.n, w.c, bad, w.count, MrfGroupingOptions{}).error.empty());
}

TEST_CASE("SEG-19: on a generated room, regions are at most a third of the supervertices") {
  SceneOptions scene;
  scene.seed = 1;
  scene.target_vertices = 500'000;
  scene.position_noise = 0.001;
  const auto room = generate_scene(scene);
  const auto g = graph_segmentation(room.positions, room.faces, GraphSegmentationOptions::paper());
  const auto r = mrf_grouping(room.faces, g.normals, room.colors, g.supervertex, g.supervertex_count, MrfGroupingOptions{});
  REQUIRE(r.error.empty());
  MESSAGE(room.positions.rows() << " vertices, " << g.supervertex_count << " supervertices, " << r.region_count << " regions");
  CHECK(g.supervertex_count > 500);
  CHECK(r.region_count * 3 <= g.supervertex_count);
  CHECK(r.region_count >= room.instances.size() / 2);
}

TEST_CASE("SEG-19: on scene0000_00 with scannet supervertices, regions are at most a third of the supervertices") {
  const auto mesh_path = data_root() / "scannet" / "scene0000_00" / "scene0000_00_vh_clean_2.ply";
  if (!std::filesystem::exists(mesh_path)) {
    MESSAGE("skipped: ../shared/data/scannet is absent");
    return;
  }
  auto mesh = sm::format::read_ply(mesh_path);
  REQUIRE(mesh.has_value());
  REQUIRE(mesh->colors.size() == mesh->positions.size());
  const auto nv = static_cast<Eigen::Index>(mesh->positions.size());
  const Eigen::Map<const Positions> p(mesh->positions.data()->data(), nv, 3);
  const Eigen::Map<const Faces> f(mesh->faces.data()->data(), static_cast<Eigen::Index>(mesh->faces.size()), 3);
  const Eigen::Map<const Colors> c(mesh->colors.data()->data(), nv, 3);
  const auto g = graph_segmentation(p, f, GraphSegmentationOptions::scannet());
  const auto r = mrf_grouping(f, g.normals, c, g.supervertex, g.supervertex_count, MrfGroupingOptions{});
  REQUIRE(r.error.empty());
  MESSAGE(g.supervertex_count << " supervertices, " << r.region_count << " regions");
  CHECK(r.region_count * 3 <= g.supervertex_count);
}

// The pattern of the paper's Table 1 on generated rooms: regions score a lower OCE than the
// supervertices they group. OCE with boundary tolerance 1 (SEG-34: the generator's truth is
// geometric, and OCE charges a one-vertex contact at a crease with the whole region). Measured
// (spec/segmentation.md SEG-19), 100k vertices: supervertex OCE 0.363–0.389, region OCE
// 0.264–0.341, a gap of 0.037–0.120 per seed and 0.068 on average; the thresholds leave room for
// noise in the generator but fail if grouping stops helping.
TEST_CASE("SEG-19: on generated rooms, region OCE is below supervertex OCE with 3x fewer regions") {
  double gap_sum = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    SceneOptions scene;
    scene.seed = static_cast<std::uint64_t>(seed);
    scene.target_vertices = 100'000;
    scene.position_noise = 0.001;
    const auto room = generate_scene(scene);
    const auto g = graph_segmentation(room.positions, room.faces, GraphSegmentationOptions::paper());
    const auto r = mrf_grouping(room.faces, g.normals, room.colors, g.supervertex, g.supervertex_count, MrfGroupingOptions{});
    REQUIRE(r.error.empty());
    std::vector<std::uint32_t> region_of_vertex(g.supervertex.size());
    for (std::size_t v = 0; v < region_of_vertex.size(); ++v) region_of_vertex[v] = r.region[g.supervertex[v]];
    const std::span<const std::array<std::uint32_t, 3>> faces(
        reinterpret_cast<const std::array<std::uint32_t, 3>*>(room.faces.data()), static_cast<std::size_t>(room.faces.rows()));
    const auto truth = without_label_boundaries(
        std::span<const std::int32_t>(room.instance_of_vertex.data(), static_cast<std::size_t>(room.instance_of_vertex.size())),
        faces, 1);
    const double sv_oce = oce(truth, std::span<const std::uint32_t>(g.supervertex)).oce;
    const double region_oce = oce(truth, std::span<const std::uint32_t>(region_of_vertex)).oce;
    MESSAGE("seed " << seed << ": " << g.supervertex_count << " supervertices OCE " << sv_oce << ", " << r.region_count
                    << " regions OCE " << region_oce);
    CHECK(r.region_count * 3 <= g.supervertex_count);
    CHECK(region_oce < sv_oce - 0.015);
    gap_sum += sv_oce - region_oce;
  }
  CHECK(gap_sum / seeds > 0.04);
}

TEST_CASE("SEG-28: a class limit merges on past ΔE ≥ 0 to two classes, never joining the stroke ends") {
  // A patchwork of many colours: unconstrained grouping keeps them apart.
  const auto w = patchwork(48, 6, [](int bx, int by) { return (bx + by) % 3 == 0 ? kRed : (bx + by) % 3 == 1 ? kGreen : kBlue; });
  MrfGroupingOptions o;
  o.gamma = 0.05;
  o.must_separate = std::array<std::uint32_t, 2>{0, w.count - 1};
  const auto free = mrf_grouping(w.f, w.n, w.c, w.sv, w.count, o);
  REQUIRE(free.error.empty());
  CHECK(free.region_count > 2);
  o.max_classes = 2;
  const auto two = mrf_grouping(w.f, w.n, w.c, w.sv, w.count, o);
  REQUIRE(two.error.empty());
  CHECK(two.region[0] != two.region[w.count - 1]);
  CHECK(two.region_count >= 2);
  CHECK(two.region_count <= 3);  // two classes; ICM may leave one piece apart at most here
  o.max_classes = 1;
  CHECK_FALSE(o.validate().empty());
}
