#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <tuple>
#include <vector>

#include "algorithms/marching_cubes.hpp"

using namespace sm::algo;

namespace {

using Segment = std::pair<int, int>;  // directed, between two edge ids

// The open (boundary) edges of a case's triangles, directed as the triangles run.
std::vector<Segment> open_edges(const MarchingCubesCase& c) {
  std::map<Segment, int> count;
  for (int t = 0; t < c.triangle_count; ++t)
    for (int k = 0; k < 3; ++k) ++count[{c.triangles[3 * t + k], c.triangles[3 * t + (k + 1) % 3]}];
  std::vector<Segment> open;
  for (const auto& [s, n] : count)
    if (!count.contains({s.second, s.first})) open.push_back(s);
  return open;
}

// The cube faces (2·axis + side) that contain both corners of an edge.
std::vector<int> faces_of_edge(int e) {
  const auto [c0, c1] = marching_cubes_edge_corners(e);
  std::vector<int> faces;
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s)
      if (((c0 >> a) & 1) == s && ((c1 >> a) & 1) == s) faces.push_back(2 * a + s);
  return faces;
}

// The edge of the neighbouring cube (across face (axis, side)) that coincides with edge e.
int edge_across(int e, int axis) {
  const auto [c0, c1] = marching_cubes_edge_corners(e);
  const int n0 = c0 ^ (1 << axis), n1 = c1 ^ (1 << axis);
  for (int f = 0; f < 12; ++f) {
    const auto [d0, d1] = marching_cubes_edge_corners(f);
    if ((d0 == n0 && d1 == n1) || (d0 == n1 && d1 == n0)) return f;
  }
  return -1;
}

struct Mesh {
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> v;
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> f;
};

// Meshes `field` on a lattice of spacing h covering [-extent, extent]³, passing only the blocks
// whose centre lies within a band of the surface (|field| ≤ band), or all blocks.
template <typename Field>
MarchingCubesResult mesh_field(Field field, double h, double extent, int block_size, bool narrow_band = true,
                               std::vector<Eigen::Vector3i>* drop = nullptr) {
  MarchingCubesOptions o;
  o.voxel_size = h;
  o.origin = Eigen::Vector3d::Constant(-extent + 0.123 * h);
  const int n = static_cast<int>(std::ceil(2 * extent / h)) + 1;
  o.dims = Eigen::Vector3i::Constant(n);
  o.block_size = block_size;
  REQUIRE(o.validate().empty());
  std::vector<Eigen::Vector3i> blocks;
  const int nb = (n - 2) / block_size + 1;
  const double half_diag = std::sqrt(3.0) * 0.5 * block_size * h;
  for (int z = 0; z < nb; ++z)
    for (int y = 0; y < nb; ++y)
      for (int x = 0; x < nb; ++x) {
        const Eigen::Vector3d c = o.origin + h * block_size * (Eigen::Vector3d(x, y, z) + Eigen::Vector3d::Constant(0.5));
        if (narrow_band && std::abs(field(c)) > half_diag + h) continue;
        if (drop && std::find(drop->begin(), drop->end(), Eigen::Vector3i(x, y, z)) != drop->end()) continue;
        blocks.emplace_back(x, y, z);
      }
  return marching_cubes(o, blocks, [&](std::size_t, const Eigen::Vector3i& b, std::span<float> s) {
    const int P = block_size + 1;
    for (int z = 0; z < P; ++z)
      for (int y = 0; y < P; ++y)
        for (int x = 0; x < P; ++x) {
          const Eigen::Vector3d p = o.origin + h * (b * block_size + Eigen::Vector3i(x, y, z)).cast<double>();
          s[(z * P + y) * P + x] = static_cast<float>(field(p));
        }
  });
}

struct Topology {
  std::size_t edges = 0, boundary_edges = 0, overshared_edges = 0, misoriented_edges = 0, components = 0;
  std::size_t unreferenced_vertices = 0;
  long euler = 0;
  double volume = 0;  // signed, by the divergence theorem
};

Topology topology(const MarchingCubesResult& r) {
  Topology t;
  const auto nv = static_cast<std::size_t>(r.positions.rows());
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<std::size_t> parent(nv);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<bool> used(nv, false);
  for (Eigen::Index i = 0; i < r.faces.rows(); ++i) {
    const Eigen::Vector3f a = r.positions.row(r.faces(i, 0)), b = r.positions.row(r.faces(i, 1)),
                          c = r.positions.row(r.faces(i, 2));
    t.volume += a.cast<double>().dot(b.cast<double>().cross(c.cast<double>())) / 6.0;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = r.faces(i, k), w = r.faces(i, (k + 1) % 3);
      ++directed[{u, w}];
      used[u] = true;
      parent[find(u)] = find(w);
    }
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> undirected;
  for (const auto& [e, n] : directed) {
    if (n > 1) ++t.misoriented_edges;
    const auto rev = directed.find({e.second, e.first});
    const int total = n + (rev == directed.end() ? 0 : rev->second);
    if (!undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)}).second) continue;
    if (total == 1) ++t.boundary_edges;
    if (total > 2) ++t.overshared_edges;
  }
  t.edges = undirected.size();
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) ++t.unreferenced_vertices;
    else if (find(v) == v) ++t.components;
  }
  t.euler = static_cast<long>(nv) - static_cast<long>(t.edges) + static_cast<long>(r.faces.rows());
  return t;
}

double sphere(const Eigen::Vector3d& p) { return p.norm() - 0.8; }
double torus(const Eigen::Vector3d& p) {
  const double q = Eigen::Vector2d(p.x(), p.y()).norm() - 0.6;
  return Eigen::Vector2d(q, p.z()).norm() - 0.25;
}

// Sorted vertex positions, rounded, to compare meshes whose vertex order differs.
std::vector<std::array<long, 3>> vertex_set(const MarchingCubesResult& r) {
  std::vector<std::array<long, 3>> out;
  for (Eigen::Index i = 0; i < r.positions.rows(); ++i)
    out.push_back({std::lround(r.positions(i, 0) * 1e5), std::lround(r.positions(i, 1) * 1e5),
                   std::lround(r.positions(i, 2) * 1e5)});
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("MC-3: every marching cubes case triangulates exactly its crossed edges, with open edges on cube faces") {
  const auto& cases = marching_cubes_cases();
  for (int k = 0; k < 256; ++k) {
    CAPTURE(k);
    std::uint16_t crossed = 0;
    for (int e = 0; e < 12; ++e) {
      const auto [c0, c1] = marching_cubes_edge_corners(e);
      if (((k >> c0) & 1) != ((k >> c1) & 1)) crossed = static_cast<std::uint16_t>(crossed | (1u << e));
    }
    CHECK(cases[k].edge_mask == crossed);
    std::uint16_t used = 0;
    for (int i = 0; i < 3 * cases[k].triangle_count; ++i) used = static_cast<std::uint16_t>(used | (1u << cases[k].triangles[i]));
    CHECK(used == crossed);
    for (const auto& [a, b] : open_edges(cases[k])) {
      const auto fa = faces_of_edge(a), fb = faces_of_edge(b);
      std::vector<int> common;
      std::set_intersection(fa.begin(), fa.end(), fb.begin(), fb.end(), std::back_inserter(common));
      CHECK(common.size() == 1);  // the segment lies in one cube face
    }
    // Complementary configurations give the same surface with opposite orientation.
    CHECK(cases[k].triangle_count <= 12);
  }
  CHECK(cases[0].triangle_count == 0);
  CHECK(cases[255].triangle_count == 0);
  CHECK(cases[1].triangle_count == 1);
}

TEST_CASE("MC-3: neighbouring marching cubes cases meet on their shared face with matching, opposite segments (no cracks)") {
  const auto& cases = marching_cubes_cases();
  int pairs = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int lo = 0; lo < 256; ++lo)
      for (int hi = 0; hi < 256; ++hi) {
        // `lo` is the cube below along `axis`, `hi` the one above: lo's side-1 corners are hi's side-0 corners.
        bool share = true;
        for (int c = 0; c < 8 && share; ++c)
          if (((c >> axis) & 1) == 1) share = ((lo >> c) & 1) == ((hi >> (c ^ (1 << axis))) & 1);
        if (!share) continue;
        ++pairs;
        std::set<Segment> on_lo, on_hi;
        for (const auto& [a, b] : open_edges(cases[lo])) {
          const auto fa = faces_of_edge(a), fb = faces_of_edge(b);
          if (std::count(fa.begin(), fa.end(), 2 * axis + 1) && std::count(fb.begin(), fb.end(), 2 * axis + 1))
            on_lo.insert({edge_across(b, axis), edge_across(a, axis)});  // reversed, in hi's numbering
        }
        for (const auto& [a, b] : open_edges(cases[hi])) {
          const auto fa = faces_of_edge(a), fb = faces_of_edge(b);
          if (std::count(fa.begin(), fa.end(), 2 * axis) && std::count(fb.begin(), fb.end(), 2 * axis))
            on_hi.insert({a, b});
        }
        if (on_lo != on_hi) {
          CAPTURE(axis);
          CAPTURE(lo);
          CAPTURE(hi);
          CHECK(on_lo == on_hi);
        }
      }
  CHECK(pairs == 3 * 256 * 16);
}

TEST_CASE("MC-1: marching cubes of a sphere is a closed, consistently oriented 2-manifold with Euler characteristic 2") {
  const auto r = mesh_field(sphere, 0.05, 1.0, 8);
  const Topology t = topology(r);
  CHECK(r.positions.rows() > 1000);
  CHECK(t.boundary_edges == 0);
  CHECK(t.overshared_edges == 0);
  CHECK(t.misoriented_edges == 0);
  CHECK(t.unreferenced_vertices == 0);
  CHECK(t.components == 1);
  CHECK(t.euler == 2);
  // Outward orientation: the signed volume is positive and close to the sphere's.
  CHECK(t.volume == doctest::Approx(4.0 / 3.0 * M_PI * 0.8 * 0.8 * 0.8).epsilon(0.02));
  for (Eigen::Index i = 0; i < r.positions.rows(); ++i)
    CHECK_MESSAGE(std::abs(r.positions.row(i).cast<double>().norm() - 0.8) < 0.01, "vertex off the sphere");
}

TEST_CASE("MC-1: marching cubes of a torus is a closed 2-manifold with Euler characteristic 0") {
  for (const double h : {0.1, 0.043, 0.02}) {
    CAPTURE(h);
    const auto r = mesh_field(torus, h, 1.0, 8);
    const Topology t = topology(r);
    CHECK(t.boundary_edges == 0);
    CHECK(t.overshared_edges == 0);
    CHECK(t.misoriented_edges == 0);
    CHECK(t.components == 1);
    CHECK(t.euler == 0);
    CHECK(t.volume > 0);
  }
}

TEST_CASE("MC-1: a sparse narrow band of blocks, all blocks and any block size give the same welded mesh") {
  const auto band = mesh_field(torus, 0.03, 1.0, 8);
  const auto dense = mesh_field(torus, 0.03, 1.0, 8, false);
  const auto b16 = mesh_field(torus, 0.03, 1.0, 16);
  const auto b3 = mesh_field(torus, 0.03, 1.0, 3);
  CHECK(band.positions.rows() == dense.positions.rows());
  CHECK(band.faces.rows() == dense.faces.rows());
  CHECK(band.blocks.size() < dense.blocks.size() / 2);
  CHECK(vertex_set(band) == vertex_set(dense));
  CHECK(vertex_set(band) == vertex_set(b16));
  CHECK(vertex_set(band) == vertex_set(b3));
  CHECK(b3.faces.rows() == band.faces.rows());
  CHECK(topology(b3).euler == 0);
}

TEST_CASE("MC-1: marching cubes leaves no duplicate vertex where a neighbouring block is missing") {
  // Drop a block the surface passes through: its cells vanish, leaving a hole whose rim vertices
  // are owned by the missing block and must still be shared by the cells around them.
  std::vector<Eigen::Vector3i> drop;
  const auto full = mesh_field(sphere, 0.05, 1.0, 4);
  for (const auto& b : full.blocks)
    if (b.z() == 8 && b.y() == 5 && b.x() >= 4) {
      drop.push_back(b);
      break;
    }
  REQUIRE(drop.size() == 1);
  const auto holed = mesh_field(sphere, 0.05, 1.0, 4, true, &drop);
  CHECK(holed.faces.rows() < full.faces.rows());
  const auto vs = vertex_set(holed);
  CHECK(std::adjacent_find(vs.begin(), vs.end()) == vs.end());
  const Topology t = topology(holed);
  CHECK(t.boundary_edges > 0);
  CHECK(t.overshared_edges == 0);
  CHECK(t.misoriented_edges == 0);
  CHECK(t.unreferenced_vertices == 0);
  CHECK(t.components == 1);
  CHECK(t.euler == 1);  // a sphere with one hole is a disk
}

TEST_CASE("MC-2: unknown (NaN) samples suppress every cell that touches them and leave no unused vertex") {
  auto half_known = [](const Eigen::Vector3d& p) { return p.x() > 0.2 ? std::nan("") : sphere(p); };
  const double h = 0.05;
  const auto r = mesh_field(half_known, h, 1.0, 8);
  const auto full = mesh_field(sphere, h, 1.0, 8);
  CHECK(r.faces.rows() > 0);
  CHECK(r.faces.rows() < full.faces.rows());
  for (Eigen::Index i = 0; i < r.positions.rows(); ++i) CHECK(r.positions(i, 0) <= 0.2f);
  const Topology t = topology(r);
  CHECK(t.boundary_edges > 0);
  CHECK(t.overshared_edges == 0);
  CHECK(t.unreferenced_vertices == 0);
  CHECK(t.euler == 1);
}

TEST_CASE("marching cubes returns, per vertex, a block whose closed box holds it") {
  MarchingCubesOptions o;
  o.voxel_size = 0.1;
  o.origin = Eigen::Vector3d::Constant(-1.03);
  o.dims = Eigen::Vector3i::Constant(22);
  o.block_size = 4;
  o.vertex_blocks = true;
  std::vector<Eigen::Vector3i> blocks;
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x) blocks.emplace_back(x, y, z);
  const auto r = marching_cubes(o, blocks, [&](std::size_t, const Eigen::Vector3i& b, std::span<float> s) {
    for (int z = 0; z < 5; ++z)
      for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 5; ++x)
          s[(z * 5 + y) * 5 + x] =
              static_cast<float>(sphere(o.origin + 0.1 * (b * 4 + Eigen::Vector3i(x, y, z)).cast<double>()));
  });
  REQUIRE(r.vertex_block.size() == static_cast<std::size_t>(r.positions.rows()));
  for (Eigen::Index i = 0; i < r.positions.rows(); ++i) {
    const Eigen::Vector3d lo = o.origin + 0.4 * r.blocks[r.vertex_block[i]].cast<double>();
    const Eigen::Vector3d p = r.positions.row(i).cast<double>().transpose();
    CHECK(((p - lo).array() >= -1e-6).all());
    CHECK(((p - lo).array() <= 0.4 + 1e-6).all());
  }
}

TEST_CASE("marching cubes rejects unusable options and blocks outside the lattice") {
  MarchingCubesOptions o;
  CHECK(!o.validate().empty());
  o.voxel_size = 0.1;
  o.dims = {10, 10, 10};
  CHECK(o.validate().empty());
  o.block_size = 0;
  CHECK(!o.validate().empty());
  o.block_size = 8;
  auto noop = [](std::size_t, const Eigen::Vector3i&, std::span<float> s) { std::fill(s.begin(), s.end(), 1.0f); };
  const std::vector<Eigen::Vector3i> outside{{2, 0, 0}};
  CHECK_THROWS_AS(marching_cubes(o, outside, noop), std::invalid_argument);
  const std::vector<Eigen::Vector3i> inside{{1, 1, 1}, {0, 0, 0}, {1, 1, 1}};
  const auto r = marching_cubes(o, inside, noop);
  CHECK(r.blocks.size() == 2);
  CHECK(r.blocks[0] == Eigen::Vector3i(0, 0, 0));
  CHECK(r.faces.rows() == 0);
}
