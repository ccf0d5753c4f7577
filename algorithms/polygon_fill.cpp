#include "algorithms/polygon_fill.hpp"

#include <opencv2/imgproc.hpp>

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

std::vector<PixelPoint> polygon_pixels(int width, int height, const std::vector<PixelPoint>& polygon) {
  if (width <= 0 || height <= 0 || polygon.empty()) return {};
  cv::Mat m = cv::Mat::zeros(height, width, CV_8UC1);
  std::vector<cv::Point> poly;
  for (const auto& p : polygon) poly.emplace_back(p.x, p.y);
  cv::fillPoly(m, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(1), cv::LINE_8);
  cv::polylines(m, std::vector<std::vector<cv::Point>>{poly}, true, cv::Scalar(1), 1, cv::LINE_8);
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
