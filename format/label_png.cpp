#include "format/label_png.hpp"

#include "format/image_io.hpp"

namespace sm::format {

namespace {

Status write_png(const std::filesystem::path& path, int width, int height, int channels, std::span<const std::uint8_t> pixels) {
  return write_encoded(path, encode_png(width, height, channels, pixels));
}

Result<DecodedImage> read_png(const std::filesystem::path& path, int channels, const char* expected) {
  auto decoded = read_decoded(path);
  if (!decoded) return decoded.error();
  if (decoded->bits != 8 || decoded->channels != channels) return Error(ErrorCode::corrupt_data, path.string() + " is not " + expected);
  return decoded;
}

}  // namespace

Status write_png8(const std::filesystem::path& path, int width, int height, std::span<const std::uint8_t> pixels) {
  if (width <= 0 || height <= 0 || pixels.size() != static_cast<std::size_t>(width) * height)
    return Error(ErrorCode::invalid_argument, path.string() + ": pixel count does not match the size");
  return write_png(path, width, height, 1, pixels);
}

Result<LabelImage> read_png8(const std::filesystem::path& path) {
  auto decoded = read_png(path, 1, "an 8-bit single-channel image");
  if (!decoded) return decoded.error();
  return LabelImage{decoded->width, decoded->height, {decoded->bytes.begin(), decoded->bytes.end()}};
}

// SceneNN packs a 32-bit label into a pixel as (R, G, B, A) = (id >> 8, id >> 16, id >> 24, id):
// the BGRA byte order of the tools that wrote the dataset.
Status write_packed_label_png(const std::filesystem::path& path, const LabelImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != static_cast<std::size_t>(image.width) * image.height)
    return Error(ErrorCode::invalid_argument, path.string() + ": pixel count does not match the size");
  std::vector<std::uint8_t> rgba(image.pixels.size() * 4);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const std::uint32_t id = image.pixels[i];
    rgba[4 * i + 0] = static_cast<std::uint8_t>(id >> 8);
    rgba[4 * i + 1] = static_cast<std::uint8_t>(id >> 16);
    rgba[4 * i + 2] = static_cast<std::uint8_t>(id >> 24);
    rgba[4 * i + 3] = static_cast<std::uint8_t>(id);
  }
  return write_png(path, image.width, image.height, 4, rgba);
}

Result<LabelImage> read_packed_label_png(const std::filesystem::path& path) {
  auto decoded = read_png(path, 4, "an 8-bit 4-channel image (SceneNN's packed labels)");
  if (!decoded) return decoded.error();
  LabelImage out{decoded->width, decoded->height, {}};
  const auto& p = decoded->bytes;
  out.pixels.resize(p.size() / 4);
  for (std::size_t i = 0; i < out.pixels.size(); ++i)
    out.pixels[i] = std::uint32_t{p[4 * i + 2]} << 24 | std::uint32_t{p[4 * i + 1]} << 16 | std::uint32_t{p[4 * i]} << 8 | p[4 * i + 3];
  return out;
}

}  // namespace sm::format
