#include <doctest/doctest.h>

#include "tests/support/shared_data.hpp"
#include "tests/support/height_grid.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include "algorithms/graph_segmentation.hpp"
#include "format/mesh_io.hpp"

using namespace sm::algo;
using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {

std::filesystem::path data_root() { return sm::testing::shared_data_dir(); }

template <typename Height>
void grid(Positions& p, Faces& f, int n, Height height) {
  sm::testing::height_grid(p, f, n, height);
}

// Two unit squares meeting at a right angle along x = 1: the floor z = 0 (x ≤ 1) and the wall
// x = 1 (z ≥ 0), sharing the fold's vertices. Vertices with x < 1 are the floor's.
void fold(Positions& p, Faces& f, int n) {
  grid(p, f, n, [](float, float) { return 0.0f; });
  const auto floor_vertices = p.rows();
  const auto floor_faces = f.rows();
  // The wall reuses the floor's last column (x = 1) as its bottom row.
  p.conservativeResize(floor_vertices + n * (n - 1), 3);
  for (int z = 1; z < n; ++z)
    for (int y = 0; y < n; ++y)
      p.row(floor_vertices + (z - 1) * n + y) << 1.0f, static_cast<float>(y) / (n - 1), static_cast<float>(z) / (n - 1);
  auto wall = [&](int z, int y) -> std::uint32_t {
    if (z == 0) return static_cast<std::uint32_t>(y * n + (n - 1));
    return static_cast<std::uint32_t>(floor_vertices + (z - 1) * n + y);
  };
  f.conservativeResize(floor_faces + 2 * (n - 1) * (n - 1), 3);
  Eigen::Index k = floor_faces;
  for (int z = 0; z + 1 < n; ++z)
    for (int y = 0; y + 1 < n; ++y) {
      f.row(k++) << wall(z, y), wall(z, y + 1), wall(z + 1, y);
      f.row(k++) << wall(z, y + 1), wall(z + 1, y + 1), wall(z + 1, y);
    }
}

std::vector<std::uint32_t> canonical(std::span<const std::int64_t> labels) {
  std::map<std::int64_t, std::uint32_t> id;
  std::vector<std::uint32_t> out(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) out[i] = id.emplace(labels[i], static_cast<std::uint32_t>(id.size())).first->second;
  return out;
}

// Rand index of two partitions: the fraction of vertex pairs on which they agree.
double rand_index(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> cell;
  std::map<std::uint32_t, double> ra, rb;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ++cell[{a[i], b[i]}];
    ++ra[a[i]];
    ++rb[b[i]];
  }
  auto pairs = [](double n) { return n * (n - 1) / 2; };
  double both = 0, sa = 0, sb = 0;
  for (const auto& [k, n] : cell) both += pairs(n);
  for (const auto& [k, n] : ra) sa += pairs(n);
  for (const auto& [k, n] : rb) sb += pairs(n);
  const double total = pairs(static_cast<double>(a.size()));
  return (total - sa - sb + 2 * both) / total;
}

}  // namespace

TEST_CASE("SEG-7: two perpendicular planes segment into at least two supervertices split along the fold") {
  Positions p;
  Faces f;
  fold(p, f, 30);
  for (auto options : {GraphSegmentationOptions::paper(), GraphSegmentationOptions::scannet()}) {
    CAPTURE(static_cast<int>(options.mode));
    const auto r = graph_segmentation(p, f, options);
    REQUIRE(r.supervertex.size() == static_cast<std::size_t>(p.rows()));
    CHECK(r.supervertex_count >= 2);
    // Away from the fold (one edge length), no supervertex holds vertices of both planes.
    std::set<std::uint32_t> floor, wall;
    const float h = 1.0f / 29;
    for (Eigen::Index v = 0; v < p.rows(); ++v) {
      if (p(v, 0) < 1.0f - 1.5f * h) floor.insert(r.supervertex[v]);
      if (p(v, 2) > 1.5f * h) wall.insert(r.supervertex[v]);
    }
    for (const auto s : floor) CHECK(wall.count(s) == 0);
  }
}

TEST_CASE("SEG-8: every supervertex has at least min_size vertices unless its connected piece is smaller") {
  Positions p;
  Faces f;
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  grid(p, f, 60, [&](float, float) { return noise(rng); });
  // An isolated triangle: a piece of 3 vertices, which can never reach min_size.
  const auto base = static_cast<std::uint32_t>(p.rows());
  p.conservativeResize(p.rows() + 3, 3);
  p.bottomRows(3) << 5, 5, 0, 6, 5, 0, 5, 6, 0;
  f.conservativeResize(f.rows() + 1, 3);
  f.bottomRows(1) << base, base + 1, base + 2;
  for (std::uint32_t min_size : {1u, 20u, 50u}) {
    for (auto options : {GraphSegmentationOptions::paper(), GraphSegmentationOptions::scannet()}) {
      options.min_size = min_size;
      options.k = options.mode == GraphSegmentationMode::paper ? 5.0 : 0.0001;  // many small pieces before the pass
      const auto r = graph_segmentation(p, f, options);
      std::vector<std::uint32_t> size(r.supervertex_count, 0);
      for (const auto s : r.supervertex) ++size[s];
      CAPTURE(min_size);
      if (min_size > 1) CHECK(r.stats.fh_components > r.supervertex_count);
      for (std::uint32_t s = 0; s < r.supervertex_count; ++s)
        if (s != r.supervertex[base]) CHECK(size[s] >= min_size);
      CHECK(size[r.supervertex[base]] == 3);
    }
  }
}

TEST_CASE("SEG-10: supervertex ids are dense and numbered in order of their smallest vertex") {
  Positions p;
  Faces f;
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  grid(p, f, 50, [&](float, float) { return noise(rng); });
  auto options = GraphSegmentationOptions::scannet();
  const auto r = graph_segmentation(p, f, options);
  REQUIRE(r.supervertex_count > 3);
  std::uint32_t next = 0;
  for (const auto s : r.supervertex) {
    CHECK(s <= next);
    if (s == next) ++next;
  }
  CHECK(next == r.supervertex_count);
}

TEST_CASE("SEG-11: graph segmentation is deterministic and independent of the thread count") {
  Positions p;
  Faces f;
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0f, 0.004f);
  grid(p, f, 120, [&](float x, float y) { return 0.1f * std::sin(9 * x) * std::cos(7 * y) + noise(rng); });
  for (auto options : {GraphSegmentationOptions::paper(), GraphSegmentationOptions::scannet()}) {
    options.threads = 1;
    const auto one = graph_segmentation(p, f, options);
    options.threads = 2;
    const auto two = graph_segmentation(p, f, options);
    options.threads = 0;
    const auto again = graph_segmentation(p, f, options);
    CHECK(one.supervertex_count > 1);
    CHECK(one.supervertex == two.supervertex);
    CHECK(one.supervertex == again.supervertex);
    CHECK(one.normals == two.normals);
  }
}

TEST_CASE("SEG-12: options with negative k, a minimum size of 0 or a bad bilateral sigma are rejected") {
  auto o = GraphSegmentationOptions::paper();
  CHECK(o.validate().empty());
  CHECK(GraphSegmentationOptions::scannet().validate().empty());
  o.k = -1;
  CHECK(o.validate().find("k") != std::string::npos);
  o = GraphSegmentationOptions::paper();
  o.min_size = 0;
  CHECK(o.validate().find("min_size") != std::string::npos);
  o = GraphSegmentationOptions::paper();
  o.normal_sigma = 0;
  CHECK(!o.validate().empty());
  o = GraphSegmentationOptions::paper();
  o.weight_scale = 0;
  CHECK(!o.validate().empty());
  o = GraphSegmentationOptions::paper();
  o.threads = -2;
  CHECK(!o.validate().empty());
}

TEST_CASE("SEG-13: scannet mode reproduces the public Segmentator's partition of scene0000_00") {
  const auto root = data_root() / "scannet";
  const auto mesh_path = root / "scene0000_00" / "scene0000_00_vh_clean_2.ply";
  const auto ref_path = root / "segmentator-reference" / "scene0000_00_vh_clean_2.0.010000.segs.json";
  if (!std::filesystem::exists(mesh_path) || !std::filesystem::exists(ref_path)) {
    MESSAGE("skipped: ../shared/data/scannet is absent");
    return;
  }
  auto mesh = sm::format::read_ply(mesh_path);
  REQUIRE(mesh.has_value());
  const auto nv = static_cast<Eigen::Index>(mesh->positions.size());
  const auto nf = static_cast<Eigen::Index>(mesh->faces.size());
  const Eigen::Map<const Positions> p(mesh->positions.data()->data(), nv, 3);
  const Eigen::Map<const Faces> f(mesh->faces.data()->data(), nf, 3);
  std::ifstream in(ref_path);
  const auto json = nlohmann::json::parse(in);
  const auto ref_ids = json.at("segIndices").get<std::vector<std::int64_t>>();
  REQUIRE(ref_ids.size() == static_cast<std::size_t>(nv));

  const auto r = graph_segmentation(p, f, GraphSegmentationOptions::scannet());
  const auto ref = canonical(ref_ids);
  std::vector<std::int64_t> ours_ids(r.supervertex.begin(), r.supervertex.end());
  const auto ours = canonical(ours_ids);
  const std::uint32_t ref_count = *std::max_element(ref.begin(), ref.end()) + 1;
  std::size_t differing = 0;
  for (std::size_t v = 0; v < ref.size(); ++v) differing += ref[v] != ours[v];
  MESSAGE("segments: ours " << r.supervertex_count << ", reference " << ref_count << "; vertices with another canonical label: "
                            << differing << "; degenerate faces " << r.stats.degenerate_faces);
  CHECK(ref_count == 667);
  CHECK(r.supervertex_count == ref_count);
  CHECK(ours == ref);
  if (ours != ref) MESSAGE("Rand index " << rand_index(ours, ref));
}
