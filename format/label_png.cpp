#include "format/label_png.hpp"

#include <opencv2/imgcodecs.hpp>

#include "format/atomic_file.hpp"

namespace sm::format {

namespace {

Status write_png(const std::filesystem::path& path, const cv::Mat& mat) {
  std::vector<uchar> bytes;
  try {
    if (!cv::imencode(".png", mat, bytes)) return Error(ErrorCode::io, "cannot encode " + path.string());
  } catch (const cv::Exception& e) {
    return Error(ErrorCode::io, "cannot encode " + path.string() + ": " + e.what());
  }
  return write_atomically(path, [&](int fd) { return write_all(fd, std::as_bytes(std::span(bytes.data(), bytes.size())), path.string()); });
}

Result<cv::Mat> read_png(const std::filesystem::path& path, int type, const char* expected) {
  auto data = read_file(path, std::size_t{1} << 30);
  if (!data) return data.error();
  cv::Mat mat;
  try {
    mat = cv::imdecode(cv::Mat(1, static_cast<int>(data->size()), CV_8U, data->data()), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Error(ErrorCode::corrupt_data, path.string() + " is not a readable image: " + e.what());
  }
  if (mat.empty()) return Error(ErrorCode::corrupt_data, path.string() + " is not a readable image");
  if (mat.type() != type) return Error(ErrorCode::corrupt_data, path.string() + " is not " + expected);
  return mat;
}

}  // namespace

Status write_png8(const std::filesystem::path& path, int width, int height, std::span<const std::uint8_t> pixels) {
  if (width <= 0 || height <= 0 || pixels.size() != static_cast<std::size_t>(width) * height)
    return Error(ErrorCode::invalid_argument, path.string() + ": pixel count does not match the size");
  return write_png(path, cv::Mat(height, width, CV_8UC1, const_cast<std::uint8_t*>(pixels.data())));
}

Result<LabelImage> read_png8(const std::filesystem::path& path) {
  auto mat = read_png(path, CV_8UC1, "an 8-bit single-channel image");
  if (!mat) return mat.error();
  LabelImage out{mat->cols, mat->rows, {}};
  out.pixels.reserve(static_cast<std::size_t>(mat->cols) * mat->rows);
  for (int y = 0; y < mat->rows; ++y)
    for (int x = 0; x < mat->cols; ++x) out.pixels.push_back(mat->at<std::uint8_t>(y, x));
  return out;
}

Status write_packed_label_png(const std::filesystem::path& path, const LabelImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != static_cast<std::size_t>(image.width) * image.height)
    return Error(ErrorCode::invalid_argument, path.string() + ": pixel count does not match the size");
  cv::Mat mat(image.height, image.width, CV_8UC4);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t id = image.pixels[static_cast<std::size_t>(y) * image.width + x];
      mat.at<cv::Vec4b>(y, x) = cv::Vec4b(static_cast<uchar>(id >> 24), static_cast<uchar>(id >> 16),
                                          static_cast<uchar>(id >> 8), static_cast<uchar>(id));
    }
  return write_png(path, mat);
}

Result<LabelImage> read_packed_label_png(const std::filesystem::path& path) {
  auto mat = read_png(path, CV_8UC4, "an 8-bit 4-channel image (SceneNN's packed labels)");
  if (!mat) return mat.error();
  LabelImage out{mat->cols, mat->rows, {}};
  out.pixels.reserve(static_cast<std::size_t>(mat->cols) * mat->rows);
  for (int y = 0; y < mat->rows; ++y)
    for (int x = 0; x < mat->cols; ++x) {
      const cv::Vec4b c = mat->at<cv::Vec4b>(y, x);
      out.pixels.push_back(std::uint32_t{c[0]} << 24 | std::uint32_t{c[1]} << 16 | std::uint32_t{c[2]} << 8 | c[3]);
    }
  return out;
}

}  // namespace sm::format
