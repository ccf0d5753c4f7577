#include <doctest/doctest.h>

#include "model/mask.hpp"

using namespace sm;
using namespace sm::model;

TEST_CASE("a mask round-trips through pixels, and uniform tiles stay uniform") {
  std::vector<RegionId> pixels(70 * 40, RegionId::none);
  pixels[5 * 70 + 66] = RegionId{9};
  auto mask = Mask::from_pixels(70, 40, pixels);
  REQUIRE(mask);
  CHECK(mask->tiles_x() == 3);
  CHECK(mask->tiles_y() == 2);
  CHECK(mask->at(66, 5) == RegionId{9});
  CHECK(mask->to_pixels() == pixels);
  CHECK(mask->tile(0)->is_uniform());
  CHECK_FALSE(mask->tile(2)->is_uniform());
}

TEST_CASE("a mask built from the wrong number of pixels or tiles is rejected") {
  std::vector<RegionId> pixels(10, RegionId::none);
  CHECK_FALSE(Mask::from_pixels(4, 4, pixels));
  CHECK_FALSE(Mask::from_tiles(64, 64, {MaskTile::uniform(RegionId::none)}));
}

TEST_CASE("equal masks have equal hashes whatever tiles they share") {
  Mask a = Mask::filled(64, 48, RegionId{3});
  std::vector<RegionId> pixels(64 * 48, RegionId{3});
  auto b = Mask::from_pixels(64, 48, pixels);
  REQUIRE(b);
  CHECK(a == *b);
  CHECK(a.content_hash() == b->content_hash());
  Mask c = a.with_tile(1, MaskTile::uniform(RegionId{4}));
  CHECK_FALSE(a == c);
  CHECK(a.content_hash() != c.content_hash());
}
