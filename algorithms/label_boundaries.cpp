#include "algorithms/label_boundaries.hpp"

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace sm::algo {

namespace {

// Calls mark(p) for each valid pixel p with a valid 4-neighbour q where differs(p, q).
template <typename Differs>
std::vector<std::uint8_t> mark_pairs(int width, int height, std::span<const std::uint8_t> valid, Differs&& differs) {
  const auto w = static_cast<std::size_t>(width);
  std::vector<std::uint8_t> out(w * static_cast<std::size_t>(height), 0);
  const auto ok = [&](std::size_t p) { return valid.empty() || valid[p] != 0; };
  tbb::parallel_for(tbb::blocked_range<int>(0, height, 32), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < width; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
        if (!ok(p)) continue;
        const auto test = [&](std::size_t q) { return ok(q) && differs(p, q); };
        if ((x > 0 && test(p - 1)) || (x + 1 < width && test(p + 1)) || (y > 0 && test(p - w)) || (y + 1 < height && test(p + w)))
          out[p] = 1;
      }
  });
  return out;
}

}  // namespace

bool DepthJump::operator()(float zp, float zq) const {
  if (zp <= 0 || zq <= 0) return false;  // nothing seen on one side: no depth to compare
  return std::abs(zp - zq) > absolute_m + relative * std::min(zp, zq);
}

std::vector<std::uint8_t> label_boundary(int width, int height, std::span<const std::int32_t> labels,
                                         std::span<const std::uint8_t> valid) {
  return mark_pairs(width, height, valid, [&](std::size_t p, std::size_t q) { return labels[p] != labels[q]; });
}

std::vector<std::uint8_t> occlusion_boundary(int width, int height, std::span<const std::int32_t> labels,
                                             std::span<const float> depth, std::span<const std::uint8_t> valid,
                                             const DepthJump& jump) {
  return mark_pairs(width, height, valid,
                    [&](std::size_t p, std::size_t q) { return labels[p] != labels[q] && jump(depth[p], depth[q]); });
}

std::vector<float> distance_to(int width, int height, std::span<const std::uint8_t> mask) {
  cv::Mat outside(height, width, CV_8UC1);
  for (std::size_t p = 0; p < mask.size(); ++p) outside.data[p] = mask[p] ? 0 : 255;
  cv::Mat distance;
  cv::distanceTransform(outside, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const float* d = distance.ptr<float>(0);
  return {d, d + mask.size()};
}

NearestPixel nearest_pixel(int width, int height, std::span<const std::uint8_t> mask) {
  cv::Mat outside(height, width, CV_8UC1), distance, labels;
  for (std::size_t p = 0; p < mask.size(); ++p) outside.data[p] = mask[p] ? 0 : 255;
  // OpenCV gives each zero pixel of the input its own label; the label read at a mask pixel names it.
  cv::distanceTransform(outside, distance, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  const int* label = labels.ptr<int>(0);
  std::vector<std::uint32_t> pixel_of_label(mask.size() + 1, 0);
  for (std::size_t p = 0; p < mask.size(); ++p)
    if (mask[p]) pixel_of_label[static_cast<std::size_t>(label[p])] = static_cast<std::uint32_t>(p);
  NearestPixel out;
  const float* d = distance.ptr<float>(0);
  out.distance.assign(d, d + mask.size());
  out.pixel.resize(mask.size());
  for (std::size_t p = 0; p < mask.size(); ++p) out.pixel[p] = pixel_of_label[static_cast<std::size_t>(label[p])];
  return out;
}

Chords find_chords(int width, int height, std::span<const std::uint8_t> boundary, std::span<const float> edge_distance,
                   std::span<const float> from_distance, double support, double min_length) {
  Chords out;
  const std::size_t n = boundary.size();
  out.of_pixel.assign(n, -1);
  cv::Mat off(height, width, CV_8UC1);
  bool any = false;
  for (std::size_t p = 0; p < n; ++p) {
    off.data[p] = boundary[p] && edge_distance[p] > support && from_distance[p] > support ? 255 : 0;
    any |= off.data[p] != 0;
  }
  if (!any) return out;
  cv::Mat components, stats, centroids;
  const int count = cv::connectedComponentsWithStats(off, components, stats, centroids, 8, CV_32S);
  std::vector<std::int32_t> chord_of(static_cast<std::size_t>(count), -1);
  for (int c = 1; c < count; ++c)
    if (std::max(stats.at<int>(c, cv::CC_STAT_WIDTH), stats.at<int>(c, cv::CC_STAT_HEIGHT)) > min_length)
      chord_of[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(out.count++);
  if (out.count == 0) return out;
  const int* component = components.ptr<int>(0);
  for (std::size_t p = 0; p < n; ++p)
    if (component[p] > 0) out.of_pixel[p] = chord_of[static_cast<std::size_t>(component[p])];
  return out;
}

}  // namespace sm::algo
