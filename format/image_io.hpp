#pragma once
// Image files: PNG/JPEG writing (atomically) and reading (PNG, JPEG, and 16-bit PGM depth), through
// format/image_codec.

#include <cstdint>
#include <filesystem>
#include <span>

#include "algorithms/image.hpp"
#include "format/image_codec.hpp"
#include "model/error.hpp"

namespace sm::format {

// 8-bit RGB as PNG (or JPEG when the path ends in .jpg/.jpeg). Renders pass PngEffort::fast.
Status write_image(const std::filesystem::path& path, const algo::RgbImage& image, PngEffort effort = PngEffort::compact);
// 16-bit single-channel PNG (depth in millimetres, label ids).
Status write_png16(const std::filesystem::path& path, int width, int height, std::span<const std::uint16_t> pixels);

// Writes an encoded image file atomically (an encoding error becomes one naming `path`).
Status write_encoded(const std::filesystem::path& path, const Result<std::vector<std::uint8_t>>& encoded);

// The file's pixels as stored; errors name the file.
Result<DecodedImage> read_decoded(const std::filesystem::path& path);

Result<algo::RgbImage> read_image(const std::filesystem::path& path);
struct Gray16 {
  int width = 0, height = 0;
  std::vector<std::uint16_t> pixels;
};
Result<Gray16> read_png16(const std::filesystem::path& path);

}  // namespace sm::format
