#include "algorithms/orientation_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sm::algo {

OrientationHistograms::OrientationHistograms(int half_window, int bins) : half_(std::max(half_window, 1)), bins_(std::max(bins, 1)) {
  for (int dy = -half_; dy <= half_; ++dy)
    for (int dx = -half_; dx <= half_; ++dx) {
      if (dx == 0 && dy == 0) continue;
      double angle = std::atan2(static_cast<double>(dy), static_cast<double>(dx));
      if (angle < 0) angle += 2 * std::numbers::pi;
      const int bin = std::min(bins_ - 1, static_cast<int>(angle / (2 * std::numbers::pi) * bins_));
      offsets_.push_back({dx, dy, bin});
    }
}

void OrientationHistograms::at(std::span<const std::uint8_t> occupied, int width, int height, int x, int y,
                               float* out) const {
  std::fill(out, out + bins_, 0.0f);
  int count = 0;
  const bool interior = x >= half_ && y >= half_ && x + half_ < width && y + half_ < height;
  for (const Offset& o : offsets_) {
    const int qx = x + o.dx, qy = y + o.dy;
    if (!interior && (qx < 0 || qy < 0 || qx >= width || qy >= height)) continue;
    if (occupied[static_cast<std::size_t>(qy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(qx)]) {
      out[o.bin] += 1.0f;
      ++count;
    }
  }
  if (count == 0) return;
  const float inv = 1.0f / static_cast<float>(count);
  for (int b = 0; b < bins_; ++b) out[b] *= inv;
}

float chi_square(const float* a, const float* b, int bins) {
  float sa = 0, sb = 0, sum = 0;
  for (int k = 0; k < bins; ++k) {
    sa += a[k];
    sb += b[k];
    const float s = a[k] + b[k];
    if (s > 0) sum += (a[k] - b[k]) * (a[k] - b[k]) / s;
  }
  if ((sa == 0) != (sb == 0)) return 1.0f;
  return 0.5f * sum;
}

}  // namespace sm::algo
