#include "algorithms/polygon_fill.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace sm::algo {

namespace {

std::vector<PixelPoint> nonzero(const cv::Mat& m) {
  std::vector<PixelPoint> out;
  for (int y = 0; y < m.rows; ++y) {
    const auto* row = m.ptr<std::uint8_t>(y);
    for (int x = 0; x < m.cols; ++x)
      if (row[x]) out.push_back({x, y});
  }
  return out;
}

}  // namespace

void fill_polygon(std::uint8_t* canvas, int width, int height, const std::vector<PixelPoint>& polygon, std::uint8_t value) {
  if (width <= 0 || height <= 0 || polygon.empty()) return;
  // Per row, the x where each edge crosses the row's centre line and the edge's direction.
  std::vector<std::vector<std::pair<double, int>>> crossings(static_cast<std::size_t>(height));
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const PixelPoint a = polygon[i], b = polygon[(i + 1) % n];
    if (a.y == b.y) continue;
    const int dir = b.y > a.y ? 1 : -1;
    const PixelPoint lo = dir > 0 ? a : b, hi = dir > 0 ? b : a;
    // Rows y with lo.y ≤ y < hi.y: half-open, so a vertex shared by two edges counts once.
    for (int y = std::max(lo.y, 0); y < std::min(hi.y, height); ++y) {
      const double t = static_cast<double>(y - lo.y) / static_cast<double>(hi.y - lo.y);
      crossings[static_cast<std::size_t>(y)].push_back({lo.x + t * (hi.x - lo.x), dir});
    }
  }
  for (int y = 0; y < height; ++y) {
    auto& row = crossings[static_cast<std::size_t>(y)];
    std::sort(row.begin(), row.end());
    int winding = 0;
    for (std::size_t k = 0; k + 1 < row.size(); ++k) {
      winding += row[k].second;
      if (winding == 0) continue;
      const int x0 = std::max(0, static_cast<int>(std::ceil(row[k].first)));
      const int x1 = std::min(width - 1, static_cast<int>(std::floor(row[k + 1].first)));
      for (int x = x0; x <= x1; ++x) canvas[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] = value;
    }
  }
  cv::Mat m(height, width, CV_8UC1, canvas);
  std::vector<cv::Point> outline;
  for (const auto& p : polygon) outline.emplace_back(p.x, p.y);
  cv::polylines(m, std::vector<std::vector<cv::Point>>{outline}, true, cv::Scalar(value), 1, cv::LINE_8);
}

std::vector<PixelPoint> polygon_pixels(int width, int height, const std::vector<PixelPoint>& polygon) {
  if (width <= 0 || height <= 0 || polygon.empty()) return {};
  cv::Mat m = cv::Mat::zeros(height, width, CV_8UC1);
  fill_polygon(m.ptr<std::uint8_t>(0), width, height, polygon);
  return nonzero(m);
}

std::vector<PixelPoint> brush_pixels(int width, int height, const std::vector<PixelPoint>& path, int radius) {
  if (width <= 0 || height <= 0 || path.empty() || radius < 0) return {};
  cv::Mat m = cv::Mat::zeros(height, width, CV_8UC1);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const cv::Point a(path[i].x, path[i].y);
    cv::circle(m, a, radius, cv::Scalar(1), cv::FILLED, cv::LINE_8);
    if (i + 1 < path.size()) cv::line(m, a, cv::Point(path[i + 1].x, path[i + 1].y), cv::Scalar(1), 2 * radius + 1, cv::LINE_8);
  }
  return nonzero(m);
}

}  // namespace sm::algo
