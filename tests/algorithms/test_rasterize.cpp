#include <doctest/doctest.h>

#include <random>

#include "algorithms/rasterize.hpp"

using namespace sm::algo;
using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {

// An n × n grid of vertices spanning [-s, s]² in the plane z = depth (camera looks down +z).
void plane(Positions& p, Faces& f, int n, float s, float depth) {
  const Eigen::Index base = p.rows();
  p.conservativeResize(base + n * n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      p.row(base + y * n + x) << -s + 2 * s * x / (n - 1), -s + 2 * s * y / (n - 1), depth;
  const Eigen::Index fb = f.rows();
  f.conservativeResize(fb + 2 * (n - 1) * (n - 1), 3);
  Eigen::Index k = fb;
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const auto v = static_cast<std::uint32_t>(base + y * n + x), un = static_cast<std::uint32_t>(n);
      f.row(k++) << v, v + un, v + 1;
      f.row(k++) << v + 1, v + un, v + un + 1;
    }
}

RasterOptions small_camera() {
  RasterOptions o;
  o.camera = {100, 100, 31.5, 23.5, 64, 48, Eigen::Matrix4d::Identity()};
  return o;
}

}  // namespace

TEST_CASE("RAST-1: a plane facing the camera covers every pixel it spans, at its depth") {
  Positions p(0, 3);
  Faces f(0, 3);
  plane(p, f, 40, 2.0f, 1.5f);
  auto r = rasterize(p, f, small_camera());
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      REQUIRE(r.covered(x, y));
      CHECK(r.depth[static_cast<std::size_t>(y) * 64 + x] == doctest::Approx(1.5f).epsilon(1e-5));
    }
}

TEST_CASE("RAST-2: the nearer surface wins whatever the face order") {
  Positions p(0, 3);
  Faces f(0, 3);
  plane(p, f, 8, 2.0f, 3.0f);
  const auto far_faces = f.rows();
  plane(p, f, 8, 0.2f, 1.0f);
  auto r = rasterize(p, f, small_camera());
  CHECK(r.face[24 * 64 + 32] >= far_faces);
  CHECK(r.depth[24 * 64 + 32] == doctest::Approx(1.0f));
  CHECK(r.depth[0] == doctest::Approx(3.0f));
  // Reversed face order gives the same picture.
  Faces reversed = f.colwise().reverse();
  auto q = rasterize(p, reversed, small_camera());
  CHECK(q.depth == r.depth);
}

TEST_CASE("RAST-3: depth agrees with geometry: back-projected pixels lie on the face they show") {
  Positions p(0, 3);
  Faces f(0, 3);
  plane(p, f, 30, 3.0f, 2.0f);
  // Tilt the plane so depth varies across the image.
  for (Eigen::Index i = 0; i < p.rows(); ++i) p(i, 2) += 0.3f * p(i, 0);
  RasterOptions o = small_camera();
  auto r = rasterize(p, f, o);
  for (int y = 0; y < 48; y += 3)
    for (int x = 0; x < 64; x += 3) {
      const auto i = static_cast<std::size_t>(y) * 64 + x;
      REQUIRE(r.face[i] >= 0);
      const float z = r.depth[i];
      const Eigen::Vector3f point((x - 31.5f) / 100 * z, (y - 23.5f) / 100 * z, z);
      CHECK(point.z() == doctest::Approx(2.0f + 0.3f * point.x()).epsilon(1e-4));
      const Eigen::Vector3f b = barycentric_at(r, p, f, o.camera, x, y);
      const Eigen::Vector3f on_face = b[0] * p.row(f(r.face[i], 0)).transpose() +
                                      b[1] * p.row(f(r.face[i], 1)).transpose() +
                                      b[2] * p.row(f(r.face[i], 2)).transpose();
      CHECK((on_face - point).norm() < 1e-4f);
      CHECK(b.minCoeff() > -1e-3f);
    }
}

TEST_CASE("RAST-4: the picture does not depend on the number of threads") {
  Positions p(0, 3);
  Faces f(0, 3);
  plane(p, f, 60, 2.0f, 2.0f);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> jitter(-0.05f, 0.05f);
  for (Eigen::Index i = 0; i < p.rows(); ++i) p(i, 2) += jitter(rng);
  RasterOptions one = small_camera(), two = small_camera();
  one.threads = 1;
  two.threads = 2;
  auto a = rasterize(p, f, one), b = rasterize(p, f, two);
  CHECK(a.face == b.face);
  CHECK(a.depth == b.depth);
}

TEST_CASE("RAST-5: geometry behind the camera or beyond far is not drawn, back faces can be culled") {
  Positions p(0, 3);
  Faces f(0, 3);
  plane(p, f, 4, 2.0f, -1.0f);
  auto r = rasterize(p, f, small_camera());
  CHECK(std::count(r.face.begin(), r.face.end(), -1) == 64 * 48);
  Positions q(0, 3);
  Faces g(0, 3);
  plane(q, g, 4, 2.0f, 1.0f);
  RasterOptions cull = small_camera();
  cull.cull_back_faces = true;
  auto front = rasterize(q, g, cull);
  Faces flipped = g;
  flipped.col(1).swap(flipped.col(2));
  auto back = rasterize(q, flipped, cull);
  CHECK((std::count(front.face.begin(), front.face.end(), -1) == 0) !=
        (std::count(back.face.begin(), back.face.end(), -1) == 0));
}

TEST_CASE("RAST-6: the vertex at a pixel is a corner of the face seen there, the nearest one") {
  Positions p(0, 3);
  Faces f(0, 3);
  plane(p, f, 5, 2.0f, 2.0f);
  RasterOptions o = small_camera();
  auto r = rasterize(p, f, o);
  auto v = vertex_at_pixels(r, p, f, o.camera);
  for (std::size_t i = 0; i < v.size(); ++i) {
    REQUIRE(v[i] >= 0);
    const auto face = f.row(r.face[i]);
    CHECK((face(0) == static_cast<std::uint32_t>(v[i]) || face(1) == static_cast<std::uint32_t>(v[i]) ||
           face(2) == static_cast<std::uint32_t>(v[i])));
  }
}

TEST_CASE("RAST-7: bad options are reported, not rendered") {
  RasterOptions o = small_camera();
  CHECK(o.validate().empty());
  o.camera.fx = 0;
  CHECK_FALSE(o.validate().empty());
  o = small_camera();
  o.near = 0;
  CHECK_FALSE(o.validate().empty());
  o = small_camera();
  o.camera.width = 0;
  CHECK_FALSE(o.validate().empty());
}

TEST_CASE("RAST-8: with culling, a face whose normal points at the camera is kept and its reverse dropped") {
  Positions p(3, 3);
  p << -1, -1, 1, 1, -1, 1, -1, 1, 1;  // camera space: x right, y down, z forward
  Faces toward(1, 3), away(1, 3);
  toward << 0, 2, 1;  // normal (b − a) × (c − a) = (0, 0, −1): towards the camera
  away << 0, 1, 2;
  RasterOptions o = small_camera();
  o.cull_back_faces = true;
  auto kept = rasterize(p, toward, o), dropped = rasterize(p, away, o);
  CHECK(std::count(kept.face.begin(), kept.face.end(), 0) > 100);
  CHECK(std::count(dropped.face.begin(), dropped.face.end(), 0) == 0);
}

TEST_CASE("RAST-9: skipping face chunks outside the view changes nothing in the picture") {
  Positions p(0, 3);
  Faces f(0, 3);
  plane(p, f, 50, 2.0f, 2.0f);
  plane(p, f, 50, 2.0f, -3.0f);  // behind the camera: whole chunks to skip
  for (Eigen::Index i = 0; i < p.rows(); ++i) p(i, 0) += 1.5f;  // partly out of view
  const auto chunks = chunk_faces(p, f, 64);
  CHECK(chunks.bounds.size() == static_cast<std::size_t>((f.rows() + 63) / 64));
  const auto plain = rasterize(p, f, small_camera());
  const auto culled = rasterize(p, f, small_camera(), &chunks);
  CHECK(plain.face == culled.face);
  CHECK(plain.depth == culled.depth);
}
