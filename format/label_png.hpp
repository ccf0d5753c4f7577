#pragma once
// 2D label images of the interchange formats (spec/interop.md): ScanNet's 8-bit instance PNGs
// (objectId + 1) beside its 16-bit label PNGs (image_io's write_png16), and SceneNN's
// 4-channel PNGs that pack a 32-bit label id as id = c0<<24 | c1<<16 | c2<<8 | c3, with the
// channels in the order OpenCV reads them (B, G, R, A).

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "model/error.hpp"

namespace sm::format {

struct LabelImage {
  int width = 0, height = 0;
  std::vector<std::uint32_t> pixels;  // row-major
};

// 8-bit single-channel PNG; every value must be ≤ 255. Atomic.
Status write_png8(const std::filesystem::path& path, int width, int height, std::span<const std::uint8_t> pixels);
Result<LabelImage> read_png8(const std::filesystem::path& path);

// SceneNN's packing. Atomic.
Status write_packed_label_png(const std::filesystem::path& path, const LabelImage& image);
Result<LabelImage> read_packed_label_png(const std::filesystem::path& path);

}  // namespace sm::format
