#pragma once
// PNG and JPEG in memory, through libpng's simplified API and libjpeg(-turbo) directly. These
// two libraries are all the formats scenemark reads and writes need; OpenCV's imgcodecs would
// bring ~140 shared libraries (GDAL and its dependencies) into every process, 0.13 s of start-up
// per command and per dataset task.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "model/error.hpp"

namespace sm::format {

// An image as its file holds it: 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGBA) channels of 8 or
// 16 bits, row-major, channels interleaved in that order.
struct DecodedImage {
  int width = 0, height = 0, channels = 0, bits = 8;
  std::vector<std::uint8_t> bytes;     // bits == 8
  std::vector<std::uint16_t> words;    // bits == 16
};

// PNG (recognised by its signature), JPEG (by its start-of-image marker) or binary PGM ("P5",
// 8 or 16 bits: some RGB-D sequences keep depth so). Errors name `what`.
Result<DecodedImage> decode_image(std::span<const std::uint8_t> file, const std::string& what);

// How hard a PNG's deflate works. `fast` (no row filters, a low zlib level) takes about a third
// of the time and suits rendered pictures of flat colours, which it compresses as well (the
// contact sheet of 20 scenes: 597 KB against 610 KB); photographs grow by about a third with it.
enum class PngEffort { compact, fast };

// PNG of 8-bit 1/3/4-channel or 16-bit 1-channel pixels.
Result<std::vector<std::uint8_t>> encode_png(int width, int height, int channels, std::span<const std::uint8_t> pixels,
                                             PngEffort effort = PngEffort::compact);
Result<std::vector<std::uint8_t>> encode_png16(int width, int height, std::span<const std::uint16_t> pixels);
// Baseline JPEG of 8-bit RGB pixels.
Result<std::vector<std::uint8_t>> encode_jpeg(int width, int height, std::span<const std::uint8_t> rgb, int quality = 95);

}  // namespace sm::format
