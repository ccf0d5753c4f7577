#pragma once
// Cleaning a projected label image against the sensor (spec/frames2d.md FR2D-3, FR2D-4):
// ScanNet's depth agreement rule and a 5 × 5 agreement (mode) filter.

#include <cstdint>
#include <span>
#include <vector>

namespace sm::algo {

struct DepthAgreementOptions {
  double absolute_m = 0.2;   // ScanNet: |rendered − sensor| ≤ 0.2 m + 1 % of the sensor depth
  double relative = 0.01;
};

// Sets to −1 every labelled pixel whose rendered depth (metres) disagrees with the sensor's
// (millimetres, 0 = no reading); pixels without a reading keep their label. Returns the number
// of pixels dropped. All spans have one entry per pixel.
std::size_t drop_depth_disagreement(std::span<std::int32_t> labels, std::span<const float> rendered_m,
                                    std::span<const std::uint16_t> sensor_mm, const DepthAgreementOptions& options);

// Each pixel takes the most frequent label of the labelled pixels in its 5 × 5 window when that
// label holds a strict majority of them, else keeps its own: thin slivers and salt noise of the
// projection vanish, boundaries stay where they are. Void stays void.
std::vector<std::int32_t> agreement_filter_5x5(int width, int height, std::span<const std::int32_t> labels);

}  // namespace sm::algo
