#include "algorithms/legend.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace sm::algo {

void draw_legend(RgbImage& image, const std::vector<LegendEntry>& entries) {
  if (entries.empty() || image.width < 40 || image.height < 40) return;
  cv::Mat canvas(image.height, image.width, CV_8UC3, image.pixels.data());  // RGB order, as stored
  const double scale = std::clamp(image.height / 900.0, 0.35, 0.8);
  const int line = static_cast<int>(26 * scale / 0.5 * 0.5) + 6, swatch = line - 8, pad = 8;
  int text_width = 0;
  for (const auto& e : entries) {
    int baseline = 0;
    text_width = std::max(text_width, cv::getTextSize(e.name, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width);
  }
  const int rows = std::min<int>(static_cast<int>(entries.size()), (image.height - 2 * pad) / line);
  const cv::Rect box(pad, pad, std::min(image.width - 2 * pad, swatch + text_width + 3 * pad), rows * line + pad);
  cv::Mat roi = canvas(box);
  roi = roi * 0.35 + cv::Scalar(255, 255, 255) * 0.65;  // translucent white panel
  for (int i = 0; i < rows; ++i) {
    const auto& e = entries[static_cast<std::size_t>(i)];
    const int y = pad + pad / 2 + i * line;
    cv::rectangle(canvas, cv::Rect(2 * pad, y, swatch, swatch), cv::Scalar(e.color[0], e.color[1], e.color[2]), cv::FILLED);
    cv::rectangle(canvas, cv::Rect(2 * pad, y, swatch, swatch), cv::Scalar(40, 40, 40), 1);
    cv::putText(canvas, e.name, cv::Point(3 * pad + swatch, y + swatch - 2), cv::FONT_HERSHEY_SIMPLEX, scale,
                cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  }
}

}  // namespace sm::algo
