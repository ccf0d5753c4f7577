#include "format/image_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

#include "format/atomic_file.hpp"

namespace sm::format {

namespace {

std::string extension_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Status write_encoded(const std::filesystem::path& path, const cv::Mat& mat) {
  std::string ext = extension_of(path);
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    return Error(ErrorCode::invalid_argument, path.string() + ": images are written as .png or .jpg");
  std::vector<uchar> bytes;
  try {
    if (!cv::imencode(ext, mat, bytes)) return Error(ErrorCode::io, "cannot encode " + path.string());
  } catch (const cv::Exception& e) {
    return Error(ErrorCode::io, "cannot encode " + path.string() + ": " + e.what());
  }
  return write_atomically(path, [&](int fd) {
    return write_all(fd, std::as_bytes(std::span(bytes.data(), bytes.size())), path.string());
  });
}

Result<cv::Mat> decode(const std::filesystem::path& path, int flags) {
  auto data = read_file(path, std::size_t{1} << 30);
  if (!data) return data.error();
  cv::Mat mat;
  try {
    mat = cv::imdecode(cv::Mat(1, static_cast<int>(data->size()), CV_8U, data->data()), flags);
  } catch (const cv::Exception& e) {
    return Error(ErrorCode::corrupt_data, path.string() + " is not a readable image: " + e.what());
  }
  if (mat.empty()) return Error(ErrorCode::corrupt_data, path.string() + " is not a readable image");
  return mat;
}

}  // namespace

Status write_image(const std::filesystem::path& path, const algo::RgbImage& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return write_encoded(path, bgr);
}

Status write_png16(const std::filesystem::path& path, int width, int height, std::span<const std::uint16_t> pixels) {
  if (pixels.size() != static_cast<std::size_t>(width) * height)
    return Error(ErrorCode::invalid_argument, path.string() + ": pixel count does not match the size");
  if (extension_of(path) != ".png") return Error(ErrorCode::invalid_argument, path.string() + ": 16-bit images are PNG");
  cv::Mat mat(height, width, CV_16UC1, const_cast<std::uint16_t*>(pixels.data()));
  return write_encoded(path, mat);
}

Result<algo::RgbImage> read_image(const std::filesystem::path& path) {
  auto mat = decode(path, cv::IMREAD_COLOR);
  if (!mat) return mat.error();
  cv::Mat rgb;
  cv::cvtColor(*mat, rgb, cv::COLOR_BGR2RGB);
  algo::RgbImage image(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y) std::copy_n(rgb.ptr<std::uint8_t>(y), rgb.cols * 3, image.at(0, y));
  return image;
}

Result<Gray16> read_png16(const std::filesystem::path& path) {
  auto mat = decode(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (!mat) return mat.error();
  if (mat->type() != CV_16UC1) return Error(ErrorCode::corrupt_data, path.string() + " is not a 16-bit single-channel image");
  Gray16 out{mat->cols, mat->rows, {}};
  out.pixels.resize(static_cast<std::size_t>(mat->cols) * mat->rows);
  for (int y = 0; y < mat->rows; ++y) std::copy_n(mat->ptr<std::uint16_t>(y), mat->cols, out.pixels.data() + static_cast<std::size_t>(y) * mat->cols);
  return out;
}

}  // namespace sm::format
