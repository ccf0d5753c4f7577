#include "format/image_io.hpp"

#include <algorithm>

#include "format/atomic_file.hpp"
#include "format/image_codec.hpp"

namespace sm::format {

namespace {

std::string extension_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

Status write_encoded(const std::filesystem::path& path, const Result<std::vector<std::uint8_t>>& encoded) {
  if (!encoded) return Error(ErrorCode::io, encoded.error().message, path.string());
  return write_atomically(path, [&](int fd) {
    return write_all(fd, std::as_bytes(std::span(encoded->data(), encoded->size())), path.string());
  });
}

Result<DecodedImage> read_decoded(const std::filesystem::path& path) {
  auto data = read_file(path, std::size_t{1} << 30);
  if (!data) return data.error();
  return decode_image(std::span(reinterpret_cast<const std::uint8_t*>(data->data()), data->size()), path.string());
}

Status write_image(const std::filesystem::path& path, const algo::RgbImage& image, PngEffort effort) {
  const std::string ext = extension_of(path);
  if (ext == ".png") return write_encoded(path, encode_png(image.width, image.height, 3, image.pixels, effort));
  if (ext == ".jpg" || ext == ".jpeg") return write_encoded(path, encode_jpeg(image.width, image.height, image.pixels));
  return Error(ErrorCode::invalid_argument, path.string() + ": images are written as .png or .jpg");
}

Status write_png16(const std::filesystem::path& path, int width, int height, std::span<const std::uint16_t> pixels) {
  if (pixels.size() != static_cast<std::size_t>(width) * height)
    return Error(ErrorCode::invalid_argument, path.string() + ": pixel count does not match the size");
  if (extension_of(path) != ".png") return Error(ErrorCode::invalid_argument, path.string() + ": 16-bit images are PNG");
  return write_encoded(path, encode_png16(width, height, pixels));
}

Result<algo::RgbImage> read_image(const std::filesystem::path& path) {
  auto decoded = read_decoded(path);
  if (!decoded) return decoded.error();
  // Any layout becomes RGB: grey is repeated, alpha dropped, 16 bits keep their high byte.
  const DecodedImage& d = *decoded;
  algo::RgbImage image(d.width, d.height);
  const std::size_t n = static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height);
  const auto sample = [&](std::size_t i) -> std::uint8_t {
    return d.bits == 16 ? static_cast<std::uint8_t>(d.words[i] >> 8) : d.bytes[i];
  };
  const std::size_t c = static_cast<std::size_t>(d.channels);
  for (std::size_t p = 0; p < n; ++p) {
    const bool colour = c >= 3;
    for (std::size_t k = 0; k < 3; ++k) image.pixels[3 * p + k] = sample(p * c + (colour ? k : 0));
  }
  return image;
}

Result<Gray16> read_png16(const std::filesystem::path& path) {
  auto decoded = read_decoded(path);
  if (!decoded) return decoded.error();
  if (decoded->bits != 16 || decoded->channels != 1)
    return Error(ErrorCode::corrupt_data, path.string() + " is not a 16-bit single-channel image");
  return Gray16{decoded->width, decoded->height, std::move(decoded->words)};
}

}  // namespace sm::format
