#include "format/image_codec.hpp"

#include <png.h>

#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <limits>

// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

namespace sm::format {

namespace {

constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;  // 268M: a hostile header allocates no more

// -- PNG: the simplified API reports errors in the control structure, no longjmp reaches us --

Result<DecodedImage> decode_png(std::span<const std::uint8_t> file, const std::string& what) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, file.data(), file.size()))
    return Error(ErrorCode::corrupt_data, what + " is not a readable PNG: " + image.message);
  if (static_cast<std::uint64_t>(image.width) * image.height > kMaxPixels) {
    png_image_free(&image);
    return Error(ErrorCode::corrupt_data, what + ": " + std::to_string(image.width) + "×" + std::to_string(image.height) +
                                              " pixels is more than an image may have");
  }
  // Read in the file's own layout (no conversion): grey or colour, with alpha or not, 8 or 16
  // bits. The simplified API takes 16-bit files as linear, so 16-bit samples come through as
  // stored (depth images), and 8-bit ones as stored too.
  image.format &= PNG_FORMAT_FLAG_ALPHA | PNG_FORMAT_FLAG_COLOR | PNG_FORMAT_FLAG_LINEAR;
  DecodedImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.channels = static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(image.format));
  out.bits = (image.format & PNG_FORMAT_FLAG_LINEAR) ? 16 : 8;
  const std::size_t samples = static_cast<std::size_t>(out.width) * out.height * static_cast<std::size_t>(out.channels);
  void* buffer = nullptr;
  if (out.bits == 16) {
    out.words.resize(samples);
    buffer = out.words.data();
  } else {
    out.bytes.resize(samples);
    buffer = out.bytes.data();
  }
  if (!png_image_finish_read(&image, nullptr, buffer, 0, nullptr))
    return Error(ErrorCode::corrupt_data, what + " is not a readable PNG: " + image.message);
  return out;
}

// Encoded once, into a buffer of libpng's upper bound for the image (asking for the size first
// would compress the image twice; deflate is most of a PNG write's time).
Result<std::vector<std::uint8_t>> write_png(png_image& image, const void* pixels, const char* what) {
  // Into libpng's upper bound, left uninitialised: zeroing it cost more than the fast encoding of
  // a flat-coloured picture (the bound is the raw image's size and more; libpng touches only the
  // pages it writes).
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(image);
  const std::unique_ptr<std::uint8_t[]> buffer(new std::uint8_t[size]);
  if (!png_image_write_to_memory(&image, buffer.get(), &size, 0, pixels, 0, nullptr))
    return Error(ErrorCode::io, std::string("cannot encode the ") + what + " PNG: " + image.message);
  return std::vector<std::uint8_t>(buffer.get(), buffer.get() + size);
}

png_image png_header(int width, int height, png_uint_32 format) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = format;
  return image;
}

// -- JPEG: libjpeg reports errors by longjmp, so the functions that call it keep only plain C
// data between the setjmp and the calls (no destructors are skipped) --

struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void jpeg_fail(j_common_ptr info) {
  auto* error = reinterpret_cast<JpegError*>(info->err);
  (*info->err->format_message)(info, error->message);
  std::longjmp(error->jump, 1);
}

// Decodes into `pixels` (allocated with malloc, RGB or grey); returns false with `message` set.
bool jpeg_decode_raw(const std::uint8_t* data, std::size_t size, unsigned char** pixels, int* width, int* height,
                     int* channels, char* message) {
  jpeg_decompress_struct info;
  JpegError error;
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = jpeg_fail;
  *pixels = nullptr;
  if (setjmp(error.jump)) {
    std::snprintf(message, JMSG_LENGTH_MAX, "%s", error.message);
    jpeg_destroy_decompress(&info);
    std::free(*pixels);
    *pixels = nullptr;
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, data, static_cast<unsigned long>(size));
  jpeg_read_header(&info, TRUE);
  if (info.num_components != 1) info.out_color_space = JCS_RGB;
  if (static_cast<std::uint64_t>(info.image_width) * info.image_height > kMaxPixels) {
    std::snprintf(message, JMSG_LENGTH_MAX, "%u×%u pixels is more than an image may have", info.image_width, info.image_height);
    jpeg_destroy_decompress(&info);
    return false;
  }
  jpeg_start_decompress(&info);
  *width = static_cast<int>(info.output_width);
  *height = static_cast<int>(info.output_height);
  *channels = info.output_components;
  const std::size_t row = static_cast<std::size_t>(*width) * static_cast<std::size_t>(*channels);
  *pixels = static_cast<unsigned char*>(std::malloc(row * static_cast<std::size_t>(*height)));
  if (!*pixels) {
    std::snprintf(message, JMSG_LENGTH_MAX, "out of memory");
    jpeg_destroy_decompress(&info);
    return false;
  }
  while (info.output_scanline < info.output_height) {
    JSAMPROW line = *pixels + row * info.output_scanline;
    jpeg_read_scanlines(&info, &line, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return true;
}

bool jpeg_encode_raw(const std::uint8_t* rgb, int width, int height, int quality, unsigned char** out, unsigned long* size,
                     char* message) {
  jpeg_compress_struct info;
  JpegError error;
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = jpeg_fail;
  *out = nullptr;
  *size = 0;
  if (setjmp(error.jump)) {
    std::snprintf(message, JMSG_LENGTH_MAX, "%s", error.message);
    jpeg_destroy_compress(&info);
    std::free(*out);
    *out = nullptr;
    return false;
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, out, size);
  info.image_width = static_cast<JDIMENSION>(width);
  info.image_height = static_cast<JDIMENSION>(height);
  info.input_components = 3;
  info.in_color_space = JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, quality, TRUE);
  jpeg_start_compress(&info, TRUE);
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  while (info.next_scanline < info.image_height) {
    JSAMPROW line = const_cast<JSAMPROW>(rgb + row * info.next_scanline);
    jpeg_write_scanlines(&info, &line, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  return true;
}

// Binary PGM: "P5", width, height and maximum value as decimal words (comments from '#' to the
// end of a line), one whitespace byte, then the samples; 16-bit samples are big-endian.
Result<DecodedImage> decode_pgm(std::span<const std::uint8_t> file, const std::string& what) {
  std::size_t at = 2;
  std::uint64_t fields[3] = {0, 0, 0};
  for (auto& field : fields) {
    while (at < file.size() && (std::isspace(file[at]) || file[at] == '#')) {
      if (file[at] == '#')
        while (at < file.size() && file[at] != '\n') ++at;
      else
        ++at;
    }
    if (at >= file.size() || !std::isdigit(file[at])) return Error(ErrorCode::corrupt_data, what + ": a PGM header field is missing");
    while (at < file.size() && std::isdigit(file[at]) && field < (std::uint64_t{1} << 32)) field = field * 10 + (file[at++] - '0');
  }
  if (at >= file.size() || !std::isspace(file[at])) return Error(ErrorCode::corrupt_data, what + ": the PGM header does not end");
  ++at;
  const auto [width, height, maxval] = fields;
  if (width == 0 || height == 0 || width * height > kMaxPixels || maxval == 0 || maxval > 65535)
    return Error(ErrorCode::corrupt_data, what + ": PGM of " + std::to_string(width) + "×" + std::to_string(height) +
                                              " with maximum " + std::to_string(maxval) + " is not an image scenemark reads");
  DecodedImage out;
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.channels = 1;
  out.bits = maxval > 255 ? 16 : 8;
  const std::size_t n = static_cast<std::size_t>(width * height), size = n * (out.bits / 8);
  if (file.size() - at < size) return Error(ErrorCode::corrupt_data, what + ": the PGM ends before its pixels do");
  if (out.bits == 8) {
    out.bytes.assign(file.begin() + static_cast<std::ptrdiff_t>(at), file.begin() + static_cast<std::ptrdiff_t>(at + n));
  } else {
    out.words.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      out.words[i] = static_cast<std::uint16_t>(file[at + 2 * i] << 8 | file[at + 2 * i + 1]);
  }
  return out;
}

bool valid_size(int width, int height) {
  return width > 0 && height > 0 && static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) <= kMaxPixels;
}

}  // namespace

Result<DecodedImage> decode_image(std::span<const std::uint8_t> file, const std::string& what) {
  if (file.size() >= 8 && png_sig_cmp(file.data(), 0, 8) == 0) return decode_png(file, what);
  if (file.size() >= 3 && file[0] == 0xFF && file[1] == 0xD8 && file[2] == 0xFF) {
    unsigned char* pixels = nullptr;
    DecodedImage out;
    char message[JMSG_LENGTH_MAX] = {};
    if (!jpeg_decode_raw(file.data(), file.size(), &pixels, &out.width, &out.height, &out.channels, message))
      return Error(ErrorCode::corrupt_data, what + " is not a readable JPEG: " + message);
    out.bytes.assign(pixels, pixels + static_cast<std::size_t>(out.width) * out.height * static_cast<std::size_t>(out.channels));
    std::free(pixels);
    return out;
  }
  if (file.size() >= 2 && file[0] == 'P' && file[1] == '5') return decode_pgm(file, what);
  return Error(ErrorCode::corrupt_data, what + " is not a readable image (neither PNG, JPEG nor PGM)");
}

Result<std::vector<std::uint8_t>> encode_png(int width, int height, int channels, std::span<const std::uint8_t> pixels,
                                             PngEffort effort) {
  if (!valid_size(width, height) || (channels != 1 && channels != 3 && channels != 4) ||
      pixels.size() != static_cast<std::size_t>(width) * height * static_cast<std::size_t>(channels))
    return Error(ErrorCode::invalid_argument, "the pixels do not match the image's size");
  const png_uint_32 format = channels == 1 ? PNG_FORMAT_GRAY : channels == 3 ? PNG_FORMAT_RGB : PNG_FORMAT_RGBA;
  png_image image = png_header(width, height, format);
  if (effort == PngEffort::fast) image.flags |= PNG_IMAGE_FLAG_FAST;
  return write_png(image, pixels.data(), "8-bit");
}

Result<std::vector<std::uint8_t>> encode_png16(int width, int height, std::span<const std::uint16_t> pixels) {
  if (!valid_size(width, height) || pixels.size() != static_cast<std::size_t>(width) * height)
    return Error(ErrorCode::invalid_argument, "the pixels do not match the image's size");
  png_image image = png_header(width, height, PNG_FORMAT_LINEAR_Y);
  return write_png(image, pixels.data(), "16-bit");
}

Result<std::vector<std::uint8_t>> encode_jpeg(int width, int height, std::span<const std::uint8_t> rgb, int quality) {
  if (!valid_size(width, height) || rgb.size() != static_cast<std::size_t>(width) * height * 3)
    return Error(ErrorCode::invalid_argument, "the pixels do not match the image's size");
  unsigned char* out = nullptr;
  unsigned long size = 0;
  char message[JMSG_LENGTH_MAX] = {};
  if (!jpeg_encode_raw(rgb.data(), width, height, quality, &out, &size, message))
    return Error(ErrorCode::io, std::string("cannot encode the JPEG: ") + message);
  std::vector<std::uint8_t> bytes(out, out + size);
  std::free(out);
  return bytes;
}

}  // namespace sm::format
