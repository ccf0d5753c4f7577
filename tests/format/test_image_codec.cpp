// PNG, JPEG and PGM in memory (format/image_codec): every layout scenemark writes reads back as
// written; damaged or hostile files are errors that name the file, never a crash.
#include <doctest/doctest.h>

#include <string>

#include "format/image_codec.hpp"

using namespace sm;
using format::DecodedImage;

namespace {

DecodedImage decoded(const Result<std::vector<std::uint8_t>>& file) {
  REQUIRE_MESSAGE(file, file.error().what());
  auto image = format::decode_image(*file, "test.png");
  REQUIRE_MESSAGE(image, image.error().what());
  return *image;
}

std::vector<std::uint8_t> ramp(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7 + i / 13);
  return v;
}

}  // namespace

TEST_CASE("IMG-1 8-bit grey, RGB and RGBA PNGs and 16-bit grey PNGs read back exactly as written") {
  for (const auto effort : {format::PngEffort::compact, format::PngEffort::fast})
    for (const int channels : {1, 3, 4}) {
      CAPTURE(channels);
      CAPTURE(effort == format::PngEffort::fast);
      const auto pixels = ramp(static_cast<std::size_t>(37 * 23 * channels));
      const DecodedImage back = decoded(format::encode_png(37, 23, channels, pixels, effort));
      CHECK(back.width == 37);
      CHECK(back.height == 23);
      CHECK(back.channels == channels);
      CHECK(back.bits == 8);
      CHECK(back.bytes == pixels);
    }
  std::vector<std::uint16_t> depth(64 * 48);
  for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = static_cast<std::uint16_t>(i * 977);  // every bit in use
  const DecodedImage back = decoded(format::encode_png16(64, 48, depth));
  CHECK(back.bits == 16);
  CHECK(back.channels == 1);
  CHECK(back.words == depth);  // no gamma: depth in millimetres stays millimetres
}

TEST_CASE("IMG-2 a JPEG reads back close to what was written, and PGM depth images are read, 8 and 16 bits") {
  std::vector<std::uint8_t> rgb(32 * 16 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(100 + (i % 3) * 40);  // flat colour
  const DecodedImage back = decoded(format::encode_jpeg(32, 16, rgb));
  REQUIRE(back.channels == 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) CHECK(std::abs(int{back.bytes[i]} - int{rgb[i]}) <= 3);

  const std::string header = "P5\n# a comment\n3 2\n65535\n";
  std::vector<std::uint8_t> pgm(header.begin(), header.end());
  for (const std::uint16_t v : {0, 1, 256, 1000, 65535, 7}) {
    pgm.push_back(static_cast<std::uint8_t>(v >> 8));
    pgm.push_back(static_cast<std::uint8_t>(v));
  }
  auto depth = format::decode_image(pgm, "depth.pgm");
  REQUIRE_MESSAGE(depth, depth.error().what());
  CHECK(depth->bits == 16);
  CHECK(depth->words == std::vector<std::uint16_t>{0, 1, 256, 1000, 65535, 7});
  const std::string small = "P5 2 1 255\n\x05\x09";
  auto grey = format::decode_image(std::span(reinterpret_cast<const std::uint8_t*>(small.data()), small.size()), "g.pgm");
  REQUIRE(grey);
  CHECK(grey->bytes == std::vector<std::uint8_t>{5, 9});
}

TEST_CASE("IMG-3 cut, damaged or hostile image files are errors naming the file") {
  auto png = format::encode_png(20, 20, 3, ramp(20 * 20 * 3));
  REQUIRE(png);
  const auto named = [](const Result<DecodedImage>& r) {
    REQUIRE_FALSE(r);
    CHECK(r.error().message.find("frame.png") != std::string::npos);
  };
  std::vector<std::uint8_t> cut(png->begin(), png->begin() + static_cast<std::ptrdiff_t>(png->size() / 2));
  named(format::decode_image(cut, "frame.png"));
  std::vector<std::uint8_t> flipped = *png;
  for (std::size_t i = 40; i < flipped.size(); i += 9) flipped[i] ^= 0x5A;
  named(format::decode_image(flipped, "frame.png"));
  const std::string text = "not an image at all";
  named(format::decode_image(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), "frame.png"));
  const std::string jpeg = "\xFF\xD8\xFF\xE0 truncated";
  named(format::decode_image(std::span(reinterpret_cast<const std::uint8_t*>(jpeg.data()), jpeg.size()), "frame.png"));
  // A PGM header that promises 100,000 × 100,000 pixels allocates nothing.
  const std::string huge = "P5 100000 100000 255\n\x01";
  named(format::decode_image(std::span(reinterpret_cast<const std::uint8_t*>(huge.data()), huge.size()), "frame.png"));
  CHECK_FALSE(format::encode_png(4, 4, 3, ramp(10)));  // wrong pixel count
}
