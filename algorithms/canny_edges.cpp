#include "algorithms/canny_edges.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace sm::algo {

std::string CannyOptions::validate() const {
  if (!(low >= 0 && high >= low && std::isfinite(high))) return "Canny thresholds need 0 ≤ low ≤ high";
  if (!(blur_sigma >= 0 && blur_sigma <= 10)) return "Canny blur σ must be 0 … 10 pixels";
  if (aperture != 3 && aperture != 5 && aperture != 7) return "Canny aperture must be 3, 5 or 7";
  return {};
}

std::vector<std::uint8_t> canny_edges(const RgbImage& image, const CannyOptions& options) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height), 0);
  if (image.width <= 0 || image.height <= 0) return out;
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  const double sigma = options.blur_sigma * std::max(image.width, image.height) / 640.0;
  if (sigma > 0) cv::GaussianBlur(grey, grey, cv::Size(0, 0), sigma);
  // The thresholds are on the gradient magnitude, which the blur divides by σ: at 640 wide
  // (σ as given) they are as given, at another size they scale with 1/σ, so that the same
  // contrast makes an edge at every resolution (FR2D-15).
  const double gain = sigma > 0 ? options.blur_sigma / sigma : 1.0;
  cv::Mat edges;
  cv::Canny(grey, edges, options.low * gain, options.high * gain, options.aperture, true);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* row = edges.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.width; ++x)
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)] = row[x] ? 1 : 0;
  }
  return out;
}

}  // namespace sm::algo
