#pragma once
// The local shape descriptor of contour alignment (paper §8): at a point p of a point set, the
// histogram of the orientations of the vectors (p, q) to the set's other points q inside a
// square window centred on p, in `bins` equal sectors of [0, 2π), normalised to sum 1 — and the
// χ² distance between two such histograms.

#include <cstdint>
#include <span>
#include <vector>

namespace sm::algo {

class OrientationHistograms {
 public:
  // `half_window` = 10 gives the paper's 21 × 21 window.
  OrientationHistograms(int half_window, int bins);

  int bins() const { return bins_; }
  // Writes the histogram at (x, y) of the set `occupied` (width × height, non-zero = a point of
  // the set) into `out` (bins() floats). A point alone in its window gets all zeros.
  void at(std::span<const std::uint8_t> occupied, int width, int height, int x, int y, float* out) const;

 private:
  static std::vector<int>& counts_buffer();  // per thread
  int half_ = 10, bins_ = 16;
  // The sector of every offset of the window, row by row; the centre's is `bins`, a spare
  // counter that is not part of the histogram.
  std::vector<int> sector_;
};

// χ²(a, b) = ½ Σ (a_k − b_k)² / (a_k + b_k) over bins where a_k + b_k > 0: in [0, 1] for
// histograms that sum to 1. An empty histogram against a non-empty one is 1 (nothing alike);
// two empty ones are 0.
float chi_square(const float* a, const float* b, int bins);

}  // namespace sm::algo
