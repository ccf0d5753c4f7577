#include "algorithms/photo_edges.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace sm::algo {

namespace {

double grey_of(const std::uint8_t* p) { return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; }

}  // namespace

PhotoBorder find_photo_border(const RgbImage& image, double dark_grey) {
  PhotoBorder b;
  const int w = image.width, h = image.height;
  if (w <= 0 || h <= 0) return b;
  const auto row_mean = [&](int y) {
    double s = 0;
    for (int x = 0; x < w; ++x) s += grey_of(image.at(x, y));
    return s / w;
  };
  const auto column_mean = [&](int x) {
    double s = 0;
    for (int y = 0; y < h; ++y) s += grey_of(image.at(x, y));
    return s / h;
  };
  const int max_rows = std::max(1, h / 20), max_columns = std::max(1, w / 20);
  while (b.top < max_rows && row_mean(b.top) < dark_grey) ++b.top;
  while (b.bottom < max_rows && row_mean(h - 1 - b.bottom) < dark_grey) ++b.bottom;
  while (b.left < max_columns && column_mean(b.left) < dark_grey) ++b.left;
  while (b.right < max_columns && column_mean(w - 1 - b.right) < dark_grey) ++b.right;
  // A side dark all the way to the limit is a dark scene (or a black render), not a frame.
  if (b.top == max_rows) b.top = 0;
  if (b.bottom == max_rows) b.bottom = 0;
  if (b.left == max_columns) b.left = 0;
  if (b.right == max_columns) b.right = 0;
  return b;
}

std::vector<float> edge_distance(int width, int height, const std::vector<std::uint8_t>& edges) {
  cv::Mat not_edge(height, width, CV_8UC1);
  for (std::size_t p = 0; p < edges.size(); ++p) not_edge.data[p] = edges[p] ? 0 : 255;
  cv::Mat distance;
  cv::distanceTransform(not_edge, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return {distance.ptr<float>(0), distance.ptr<float>(0) + static_cast<std::size_t>(width) * static_cast<std::size_t>(height)};
}

EdgeMap photo_edges(const RgbImage& image, const CannyOptions& options) {
  EdgeMap m;
  m.width = image.width, m.height = image.height;
  m.edges = canny_edges(image, options);
  m.valid.assign(m.edges.size(), 1);
  m.border = find_photo_border(image);
  if (m.border.any()) {
    const double sigma = options.blur_sigma * std::max(image.width, image.height) / 640.0;
    m.margin = static_cast<int>(std::ceil(3 * sigma)) + 1;
  }
  const auto inset = [&](int side) { return side ? side + m.margin : 0; };
  const int x0 = inset(m.border.left), y0 = inset(m.border.top);
  const int x1 = m.width - inset(m.border.right), y1 = m.height - inset(m.border.bottom);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (x < x0 || x >= x1 || y < y0 || y >= y1) {
        const std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(x);
        m.valid[p] = 0;
        m.edges[p] = 0;
      }
  if (m.width > 0 && m.height > 0) m.distance = edge_distance(m.width, m.height, m.edges);
  return m;
}

}  // namespace sm::algo
