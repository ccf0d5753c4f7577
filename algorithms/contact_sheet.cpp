#include "algorithms/contact_sheet.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace sm::algo {

std::string ContactSheetOptions::validate() const {
  if (tile_width < 16 || tile_height < 16 || tile_width > 4096 || tile_height > 4096)
    return "tile size " + std::to_string(tile_width) + "x" + std::to_string(tile_height) + " is outside 16 … 4096";
  if (columns < 0) return "columns must not be negative";
  if (caption_height < 0 || gap < 0) return "caption height and gap must not be negative";
  return {};
}

RgbImage contact_sheet(const std::vector<ContactSheetTile>& tiles, const ContactSheetOptions& o) {
  const int n = std::max<int>(1, static_cast<int>(tiles.size()));
  const int columns = o.columns > 0 ? std::min(o.columns, n) : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + columns - 1) / columns;
  const int cell_w = o.tile_width + o.gap, cell_h = o.tile_height + o.caption_height + o.gap;
  RgbImage sheet(columns * cell_w + o.gap, rows * cell_h + o.gap, {236, 236, 236});
  cv::Mat canvas(sheet.height, sheet.width, CV_8UC3, sheet.pixels.data());  // RGB order, as stored
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const auto& tile = tiles[i];
    const int x0 = o.gap + static_cast<int>(i % static_cast<std::size_t>(columns)) * cell_w;
    const int y0 = o.gap + static_cast<int>(i / static_cast<std::size_t>(columns)) * cell_h;
    const cv::Rect box(x0, y0, o.tile_width, o.tile_height);
    if (tile.image && tile.image->width > 0 && tile.image->height > 0) {
      const cv::Mat picture(tile.image->height, tile.image->width, CV_8UC3, const_cast<std::uint8_t*>(tile.image->pixels.data()));
      const double scale = std::min(static_cast<double>(o.tile_width) / picture.cols, static_cast<double>(o.tile_height) / picture.rows);
      const int w = std::max(1, static_cast<int>(picture.cols * scale)), h = std::max(1, static_cast<int>(picture.rows * scale));
      cv::Mat scaled;
      cv::resize(picture, scaled, cv::Size(w, h), 0, 0, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
      canvas(box) = cv::Scalar(255, 255, 255);
      scaled.copyTo(canvas(cv::Rect(x0 + (o.tile_width - w) / 2, y0 + (o.tile_height - h) / 2, w, h)));
    } else {
      canvas(box) = cv::Scalar(90, 90, 90);
      cv::line(canvas, box.tl(), box.br() - cv::Point(1, 1), cv::Scalar(150, 150, 150), 2);
      cv::line(canvas, cv::Point(box.x, box.y + box.height - 1), cv::Point(box.x + box.width - 1, box.y),
               cv::Scalar(150, 150, 150), 2);
    }
    const cv::Scalar frame = tile.failed ? cv::Scalar(200, 30, 30) : cv::Scalar(160, 160, 160);
    cv::rectangle(canvas, box, frame, tile.failed ? 3 : 1);
    if (o.caption_height > 0) {
      const double font = std::clamp(o.caption_height / 36.0, 0.3, 0.8);
      std::string caption = tile.caption;
      int baseline = 0;
      // Shorten from the front: the ends of scene names tell them apart.
      while (caption.size() > 4 && cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).width > o.tile_width)
        caption = ".." + caption.substr(3);
      cv::putText(canvas, caption, cv::Point(x0 + 2, y0 + o.tile_height + o.caption_height - 6), cv::FONT_HERSHEY_SIMPLEX,
                  font, tile.failed ? cv::Scalar(190, 20, 20) : cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
    }
  }
  return sheet;
}

}  // namespace sm::algo
