#include "algorithms/projection_filters.hpp"

#include <cmath>

namespace sm::algo {

std::size_t drop_depth_disagreement(std::span<std::int32_t> labels, std::span<const float> rendered_m,
                                    std::span<const std::uint16_t> sensor_mm, const DepthAgreementOptions& options) {
  std::size_t dropped = 0;
  for (std::size_t p = 0; p < labels.size() && p < rendered_m.size() && p < sensor_mm.size(); ++p) {
    if (labels[p] < 0 || sensor_mm[p] == 0) continue;
    const double sensor = sensor_mm[p] * 0.001;
    if (std::fabs(double{rendered_m[p]} - sensor) > options.absolute_m + options.relative * sensor) {
      labels[p] = -1;
      ++dropped;
    }
  }
  return dropped;
}

std::vector<std::int32_t> agreement_filter_5x5(int width, int height, std::span<const std::int32_t> labels) {
  std::vector<std::int32_t> out(labels.begin(), labels.end());
  if (width <= 0 || height <= 0 || labels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) return out;
  const auto at = [&](int x, int y) { return labels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; };
  std::int32_t values[25];
  int counts[25];
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::int32_t own = at(x, y);
      if (own < 0) continue;
      int distinct = 0, total = 0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= width || qy >= height) continue;
          const std::int32_t l = at(qx, qy);
          if (l < 0) continue;
          ++total;
          int k = 0;
          while (k < distinct && values[k] != l) ++k;
          if (k == distinct) values[distinct] = l, counts[distinct++] = 0;
          ++counts[k];
        }
      for (int k = 0; k < distinct; ++k)
        if (2 * counts[k] > total) {
          out[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] = values[k];
          break;
        }
    }
  return out;
}

}  // namespace sm::algo
