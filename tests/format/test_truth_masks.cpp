// Ground-truth instance masks for eval oce2d (spec/frames2d.md FR2D-31) and the void rule in 2D
// (SEG-35): beside instance/, a label/ image's class 0 makes an instance pixel void.
#include <doctest/doctest.h>

#include "format/frame_images.hpp"
#include "format/image_io.hpp"
#include "format/label_png.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

TEST_CASE("SEG-35 FR2D-31: an instance pixel whose label/ class is 0 is void unless unlabelled regions count") {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.path() / "instance");
  std::filesystem::create_directories(dir.path() / "label");
  // 4×1: void, object 0 (class 5), object 1 (class 0: unannotated), object 1 (class 0).
  const std::vector<std::uint8_t> instance{0, 1, 2, 2};
  const std::vector<std::uint16_t> label{0, 5, 0, 0};
  REQUIRE(format::write_png8(dir.path() / "instance" / "0.png", 4, 1, instance));
  REQUIRE(format::write_png16(dir.path() / "label" / "0.png", 4, 1, label));
  auto v = format::truth_mask_source(dir.path())(0, 4, 1);
  REQUIRE_MESSAGE(v, testing::error_text(v));
  CHECK(*v == std::vector<std::int32_t>{-1, 0, -1, -1});
  auto c = format::truth_mask_source(dir.path(), ops::Unlabelled::object)(0, 4, 1);
  REQUIRE(c);
  CHECK(*c == std::vector<std::int32_t>{-1, 0, 1, 1});
  // Without label/ (generate's layout) nothing more is void.
  std::filesystem::remove_all(dir.path() / "label");
  auto plain = format::truth_mask_source(dir.path())(0, 4, 1);
  REQUIRE(plain);
  CHECK(*plain == std::vector<std::int32_t>{-1, 0, 1, 1});
  // A label image of another size is an error naming it.
  std::filesystem::create_directories(dir.path() / "label");
  REQUIRE(format::write_png16(dir.path() / "label" / "0.png", 2, 1, std::vector<std::uint16_t>{1, 1}));
  auto bad = format::truth_mask_source(dir.path())(0, 4, 1);
  REQUIRE_FALSE(bad);
  CHECK(testing::error_text(bad).find("label") != std::string::npos);
}
