#include "algorithms/orientation_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sm::algo {

OrientationHistograms::OrientationHistograms(int half_window, int bins) : half_(std::max(half_window, 1)), bins_(std::max(bins, 1)) {
  const int side = 2 * half_ + 1;
  sector_.assign(static_cast<std::size_t>(side) * static_cast<std::size_t>(side), bins_);  // the centre: the spare counter
  for (int dy = -half_; dy <= half_; ++dy)
    for (int dx = -half_; dx <= half_; ++dx) {
      if (dx == 0 && dy == 0) continue;
      double angle = std::atan2(static_cast<double>(dy), static_cast<double>(dx));
      if (angle < 0) angle += 2 * std::numbers::pi;
      sector_[static_cast<std::size_t>(dy + half_) * static_cast<std::size_t>(side) + static_cast<std::size_t>(dx + half_)] =
          std::min(bins_ - 1, static_cast<int>(angle / (2 * std::numbers::pi) * bins_));
    }
}

// Row by row, sixteen pixels tested at a time: a window holds a few dozen points of a contour
// or an edge map among its 441 pixels, so the set ones are found by their bit masks and only
// they are binned (about a quarter of the time of testing every offset).
void OrientationHistograms::at(std::span<const std::uint8_t> occupied, int width, int height, int x, int y,
                               float* out) const {
  std::vector<int>& counts = counts_buffer();
  counts.assign(static_cast<std::size_t>(bins_) + 1, 0);  // + the spare counter of the centre
  const int side = 2 * half_ + 1;
  const int x0 = std::max(0, x - half_), x1 = std::min(width - 1, x + half_);
  for (int qy = std::max(0, y - half_); qy <= std::min(height - 1, y + half_); ++qy) {
    const std::uint8_t* row = occupied.data() + static_cast<std::size_t>(qy) * static_cast<std::size_t>(width);
    const int* sector = sector_.data() + static_cast<std::size_t>(qy - y + half_) * static_cast<std::size_t>(side) + half_ - x;
    int qx = x0;
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    for (; qx + 16 <= x1 + 1; qx += 16) {
      unsigned set = static_cast<unsigned>(
                         _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + qx)), zero))) ^
                     0xffffu;
      while (set) {
        ++counts[static_cast<std::size_t>(sector[qx + __builtin_ctz(set)])];
        set &= set - 1;
      }
    }
#endif
    for (; qx <= x1; ++qx)
      if (row[qx]) ++counts[static_cast<std::size_t>(sector[qx])];
  }
  int count = 0;
  for (int b = 0; b < bins_; ++b) count += counts[static_cast<std::size_t>(b)];
  std::fill(out, out + bins_, 0.0f);
  if (count == 0) return;
  const float inv = 1.0f / static_cast<float>(count);
  for (int b = 0; b < bins_; ++b) out[b] = static_cast<float>(counts[static_cast<std::size_t>(b)]) * inv;
}

std::vector<int>& OrientationHistograms::counts_buffer() {
  thread_local std::vector<int> counts;
  return counts;
}

float chi_square(const float* a, const float* b, int bins) {
  float sa = 0, sb = 0, sum = 0;
  int k = 0;
#if defined(__SSE2__)
  // Four bins at a time, no branch (alignment computes k of these per contour point); empty
  // bins (a + b = 0) add nothing, as below.
  __m128 vsa = _mm_setzero_ps(), vsb = vsa, vsum = vsa;
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  for (; k + 4 <= bins; k += 4) {
    const __m128 x = _mm_loadu_ps(a + k), y = _mm_loadu_ps(b + k);
    const __m128 s = _mm_add_ps(x, y), d = _mm_sub_ps(x, y);
    const __m128 some = _mm_cmpgt_ps(s, zero);
    const __m128 q = _mm_div_ps(_mm_mul_ps(d, d), _mm_or_ps(_mm_and_ps(some, s), _mm_andnot_ps(some, one)));
    vsa = _mm_add_ps(vsa, x);
    vsb = _mm_add_ps(vsb, y);
    vsum = _mm_add_ps(vsum, _mm_and_ps(some, q));
  }
  alignas(16) float lanes[3][4];
  _mm_store_ps(lanes[0], vsa);
  _mm_store_ps(lanes[1], vsb);
  _mm_store_ps(lanes[2], vsum);
  sa = (lanes[0][0] + lanes[0][1]) + (lanes[0][2] + lanes[0][3]);
  sb = (lanes[1][0] + lanes[1][1]) + (lanes[1][2] + lanes[1][3]);
  sum = (lanes[2][0] + lanes[2][1]) + (lanes[2][2] + lanes[2][3]);
#endif
  for (; k < bins; ++k) {
    sa += a[k];
    sb += b[k];
    const float s = a[k] + b[k];
    if (s > 0) sum += (a[k] - b[k]) * (a[k] - b[k]) / s;
  }
  if ((sa == 0) != (sb == 0)) return 1.0f;
  return 0.5f * sum;
}

}  // namespace sm::algo
