#include <doctest/doctest.h>

#include "model/segmentation.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using namespace sm::model;

TEST_CASE("INV-4: supervertex indices must be dense") {
  HugeVector<SupervertexIndex> sv{0, 0, 2, 2};
  auto seg = Segmentation::create(std::move(sv));
  REQUIRE_FALSE(seg);
  CHECK(seg.error().message.find("supervertex 1") != std::string::npos);
}

TEST_CASE("a segmentation indexes the vertices of each supervertex in ascending order") {
  HugeVector<SupervertexIndex> sv{1, 0, 1, 2, 0};
  auto seg = Segmentation::create(std::move(sv));
  REQUIRE(seg);
  const auto& s = **seg;
  CHECK(s.supervertex_count() == 3);
  CHECK(std::vector<VertexIndex>(s.vertices_of(0).begin(), s.vertices_of(0).end()) == std::vector<VertexIndex>{1, 4});
  CHECK(std::vector<VertexIndex>(s.vertices_of(1).begin(), s.vertices_of(1).end()) == std::vector<VertexIndex>{0, 2});
  CHECK(s.size_of(2) == 1);
}

TEST_CASE("block segmentation of a grid has one supervertex per block") {
  auto seg = testing::block_segmentation(10, 10, 5);
  CHECK(seg->supervertex_count() == 4);
  CHECK(seg->size_of(3) == 25);
}
