#include <doctest/doctest.h>

#include <limits>

#include "model/mesh.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using namespace sm::model;

namespace {
MeshData triangle() {
  MeshData d;
  d.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
  d.faces = {Face{0, 1, 2}};
  return d;
}
}  // namespace

TEST_CASE("INV-1: a mesh rejects a face that names a vertex beyond the vertex count") {
  MeshData d = triangle();
  d.faces.push_back({0, 1, 3});
  auto mesh = Mesh::create(std::move(d));
  REQUIRE_FALSE(mesh);
  CHECK(mesh.error().code == ErrorCode::out_of_range);
  CHECK(mesh.error().message.find("face 1") != std::string::npos);
}

TEST_CASE("INV-2: a mesh rejects non-finite positions and normals, naming the vertex") {
  MeshData d = triangle();
  d.positions[2].y() = std::numeric_limits<float>::quiet_NaN();
  auto mesh = Mesh::create(std::move(d));
  REQUIRE_FALSE(mesh);
  CHECK(mesh.error().message.find("vertex 2") != std::string::npos);

  MeshData n = triangle();
  n.normals = {Vec3f(0, 0, 1), Vec3f(0, 0, 1), Vec3f(0, 0, std::numeric_limits<float>::infinity())};
  CHECK_FALSE(Mesh::create(std::move(n)));
}

TEST_CASE("INV-2: colours and normals are either absent or one per vertex") {
  MeshData d = triangle();
  d.colors = {Rgb8{1, 2, 3}};
  CHECK_FALSE(Mesh::create(std::move(d)));
}

TEST_CASE("a mesh's content hash depends on every array and nothing else") {
  auto a = Mesh::create(triangle());
  auto b = Mesh::create(triangle());
  REQUIRE(a);
  REQUIRE(b);
  CHECK((*a)->content_hash() == (*b)->content_hash());
  MeshData d = triangle();
  d.colors = {Rgb8{1, 2, 3}, Rgb8{1, 2, 3}, Rgb8{1, 2, 3}};
  auto c = Mesh::create(std::move(d));
  CHECK((*c)->content_hash() != (*a)->content_hash());
}

TEST_CASE("matrix views of a mesh are #V by 3 and #F by 3 over the same storage") {
  auto mesh = testing::grid_mesh(4, 3);
  CHECK(mesh->position_matrix().rows() == 12);
  CHECK(mesh->face_matrix().rows() == 12);
  CHECK(mesh->position_matrix()(5, 0) == doctest::Approx(0.01f));
  CHECK(mesh->face_matrix()(0, 2) == 4);
}
