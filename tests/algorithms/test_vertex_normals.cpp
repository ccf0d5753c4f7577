#include <doctest/doctest.h>

#include "tests/support/height_grid.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <utility>

#include "algorithms/vertex_normals.hpp"

using namespace sm::algo;
using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {

template <typename Height>
void grid(Positions& p, Faces& f, int n, Height height) {
  sm::testing::height_grid(p, f, n, height);
}

// A UV sphere of radius r around the origin, outward-facing triangles.
void sphere(Positions& p, Faces& f, int rings, int segments, float r) {
  p.resize(2 + (rings - 1) * segments, 3);
  p.row(0) << 0, 0, r;
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = std::numbers::pi * i / rings, ph = 2 * std::numbers::pi * j / segments;
      p.row(1 + (i - 1) * segments + j) << static_cast<float>(r * std::sin(th) * std::cos(ph)),
          static_cast<float>(r * std::sin(th) * std::sin(ph)), static_cast<float>(r * std::cos(th));
    }
  const auto south = static_cast<std::uint32_t>(p.rows() - 1);
  p.row(south) << 0, 0, -r;
  std::vector<std::array<std::uint32_t, 3>> tris;
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * segments + (j % segments)); };
  for (int j = 0; j < segments; ++j) tris.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      tris.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      tris.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < segments; ++j) tris.push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
  f.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t k = 0; k < tris.size(); ++k) f.row(static_cast<Eigen::Index>(k)) << tris[k][0], tris[k][1], tris[k][2];
}

VertexNormalsOptions scannet_flavour() {
  VertexNormalsOptions o;
  o.flavour = NormalsFlavour::scannet;
  return o;
}

}  // namespace

TEST_CASE("SEG-1: the vertex normals of a plane are its unit normal in both flavours") {
  Positions p;
  Faces f;
  grid(p, f, 20, [](float, float) { return 0.0f; });
  for (const auto& options : {VertexNormalsOptions{}, scannet_flavour()}) {
    const auto r = vertex_normals(p, f, options);
    REQUIRE(r.normals.rows() == p.rows());
    for (Eigen::Index v = 0; v < p.rows(); ++v) {
      CHECK(r.normals(v, 0) == doctest::Approx(0.0f).epsilon(1e-6));
      CHECK(r.normals(v, 1) == doctest::Approx(0.0f).epsilon(1e-6));
      CHECK(r.normals(v, 2) == doctest::Approx(1.0f).epsilon(1e-6));
    }
    CHECK(r.degenerate_faces == 0);
    CHECK(r.fallback_vertices == 0);
  }
}

TEST_CASE("SEG-1: the paper normals of a sphere point radially and have unit length") {
  Positions p;
  Faces f;
  sphere(p, f, 40, 80, 2.0f);
  const auto r = vertex_normals(p, f, VertexNormalsOptions{});
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    const Eigen::Vector3f radial = p.row(v).transpose().normalized();
    CHECK(r.normals.row(v).norm() == doctest::Approx(1.0f).epsilon(1e-5));
    CHECK(r.normals.row(v).dot(radial.transpose()) > 0.999f);
  }
  CHECK(r.mean_edge_length > 0.0);
}

TEST_CASE("SEG-2: scannet flavour is the Segmentator's unweighted running mean of face normals, not renormalised") {
  // Vertex 0 is in a face with normal +z and one with normal +x, of very different areas.
  Positions p(5, 3);
  p << 0, 0, 0,  //
      10, 0, 0,  // face 0: large, normal +z
      0, 10, 0,  //
      0, 1, 0,   // face 1: small, normal +x
      0, 0, 1;
  Faces f(2, 3);
  f << 0, 1, 2, 0, 3, 4;
  const auto s = vertex_normals(p, f, scannet_flavour());
  CHECK(s.normals(0, 0) == 0.5f);
  CHECK(s.normals(0, 1) == 0.0f);
  CHECK(s.normals(0, 2) == 0.5f);  // lerp(lerp(0, z, 1), x, 1/2): length 0.707, kept
  const auto a = vertex_normals(p, f, VertexNormalsOptions{.smoothing = 0});
  // Area-weighted (paper): the large face dominates, and the result is a unit vector.
  CHECK(a.normals.row(0).norm() == doctest::Approx(1.0f));
  CHECK(a.normals(0, 2) > 0.99f);
  CHECK(a.normals(0, 0) == doctest::Approx(1.0f / std::sqrt(1.0f + 100.0f * 100.0f)).epsilon(1e-4));
}

TEST_CASE("SEG-3: degenerate faces and duplicate vertices never give NaN, and faceless vertices take the fallback normal") {
  Positions p;
  Faces f;
  grid(p, f, 6, [](float, float) { return 0.0f; });
  const auto base = static_cast<std::uint32_t>(p.rows());
  p.conservativeResize(base + 4, 3);
  p.row(base) << 0.5f, 0.5f, 0.0f;      // only in degenerate faces, next to grid vertices
  p.row(base + 1) = p.row(0);           // a duplicate of grid vertex 0
  p.row(base + 2) << 2.0f, 2.0f, 2.0f;  // in a face with itself twice
  p.row(base + 3) << 9.0f, 9.0f, 9.0f;  // in no face at all
  const auto nf = f.rows();
  f.conservativeResize(nf + 4, 3);
  f.row(nf) << 0, 1, 1;                      // repeated index
  f.row(nf + 1) << base, 7, 7;               // repeated index: base is in no face of non-zero area
  f.row(nf + 2) << 0, base + 1, 1;           // duplicate vertex: collinear, zero area
  f.row(nf + 3) << base + 2, base + 2, base + 2;
  for (const auto& options : {VertexNormalsOptions{}, scannet_flavour()}) {
    CAPTURE(static_cast<int>(options.flavour));
    const auto r = vertex_normals(p, f, options);
    REQUIRE(r.normals.rows() == p.rows());
    CHECK(r.normals.allFinite());
    CHECK(r.degenerate_faces == 4);
    CHECK(r.fallback_vertices == 4);  // base, base + 1 (neighbours' mean), base + 2 and base + 3 (lone)
    for (Eigen::Index v = 0; v < p.rows(); ++v) CHECK(r.normals.row(v).norm() == doctest::Approx(1.0f).epsilon(1e-5));
    // base's neighbours (7 and, through no valid face, nothing else) lie in the plane: +z.
    CHECK(r.normals(base, 2) == doctest::Approx(1.0f));
    CHECK(r.normals(base + 1, 2) == doctest::Approx(1.0f));  // neighbours 0 and 1
    CHECK(r.normals(base + 3, 2) == 1.0f);
    CHECK(r.normals(0, 2) == doctest::Approx(1.0f));
  }
}

TEST_CASE("SEG-4: the bilateral filter smooths noise but keeps a fold sharp") {
  Positions p;
  Faces f;
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  grid(p, f, 50, [&](float, float) { return noise(rng); });
  VertexNormalsOptions raw;
  raw.smoothing = 0;
  VertexNormalsOptions smooth;
  smooth.iterations = 3;
  auto spread = [&](const NormalsMatrix& n) {
    double s = 0;
    for (Eigen::Index v = 0; v < n.rows(); ++v) s += 1.0 - n(v, 2);
    return s / static_cast<double>(n.rows());
  };
  const double before = spread(vertex_normals(p, f, raw).normals);
  const double after = spread(vertex_normals(p, f, smooth).normals);
  CHECK(after < 0.7 * before);

  // A fold: z = max(0, x − 0.5) · 1 (45°), normals two rings away keep their side's direction.
  grid(p, f, 41, [](float x, float) { return x > 0.5f ? x - 0.5f : 0.0f; });
  const auto r = vertex_normals(p, f, smooth);
  const Eigen::Vector3f flat(0, 0, 1), slope = Eigen::Vector3f(-1, 0, 1).normalized();
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    if (p(v, 0) < 0.5f - 2.5f / 40) CHECK(r.normals.row(v).dot(flat.transpose()) > 0.9999f);
    if (p(v, 0) > 0.5f + 2.5f / 40) CHECK(r.normals.row(v).dot(slope.transpose()) > 0.9999f);
  }
}

TEST_CASE("SEG-5: the vertex graph lists every undirected mesh edge once, in ascending half-edge order") {
  Positions p;
  Faces f;
  const int n = 7;
  grid(p, f, n, [](float, float) { return 0.0f; });
  const auto edges = vertex_graph_edges(f, static_cast<std::size_t>(p.rows()));
  CHECK(edges.size() == static_cast<std::size_t>(2 * n * (n - 1) + (n - 1) * (n - 1)));
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (k > 0) CHECK(edges[k - 1] < edges[k]);
    auto [a, b] = half_edge_ends(f, edges[k]);
    CHECK(seen.insert({std::min(a, b), std::max(a, b)}).second);
  }
  // Every face side is one of them.
  for (Eigen::Index t = 0; t < f.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t a = f(t, c), b = f(t, (c + 1) % 3);
      CHECK(seen.count({std::min(a, b), std::max(a, b)}) == 1);
    }
}

TEST_CASE("SEG-11: vertex normals do not depend on the thread count") {
  Positions p;
  Faces f;
  std::mt19937 rng(9);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  grid(p, f, 200, [&](float x, float y) { return 0.05f * std::sin(20 * x * y) + noise(rng); });
  VertexNormalsOptions o;
  o.iterations = 2;
  o.threads = 1;
  const auto one = vertex_normals(p, f, o);
  o.threads = 2;
  const auto two = vertex_normals(p, f, o);
  CHECK(one.normals == two.normals);
  CHECK(one.mean_edge_length == two.mean_edge_length);
}

TEST_CASE("SEG-12: normal options with negative smoothing, a non-positive range sigma or bad iterations are rejected") {
  VertexNormalsOptions o;
  CHECK(o.validate().empty());
  o.smoothing = -0.1;
  CHECK(o.validate().find("smoothing") != std::string::npos);
  o = {};
  o.normal_sigma = 0;
  CHECK(o.validate().find("normal_sigma") != std::string::npos);
  o = {};
  o.iterations = -1;
  CHECK(!o.validate().empty());
}
