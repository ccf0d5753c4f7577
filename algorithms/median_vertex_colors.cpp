#include "algorithms/median_vertex_colors.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sm::algo {

std::string MedianColorOptions::validate() const {
  if (!(depth_tolerance >= 0) || !std::isfinite(depth_tolerance)) return "depth tolerance must be >= 0";
  if (!(relative_tolerance >= 0) || !std::isfinite(relative_tolerance)) return "relative tolerance must be >= 0";
  return {};
}

MedianVertexColors::MedianVertexColors(const PositionsView& positions, const FacesView& faces,
                                       const MedianColorOptions& options)
    : positions_(positions), faces_(faces), options_(options), chunks_(chunk_faces(positions, faces)) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument("MedianColorOptions: " + e);
}

std::size_t MedianVertexColors::add_frame(const RgbImage& color, const Camera& camera) {
  if (color.width != camera.width || color.height != camera.height)
    throw std::invalid_argument("MedianVertexColors::add_frame: image size disagrees with the camera");
  RasterOptions raster;
  raster.camera = camera;
  raster.near = 0.01;
  const RasterResult seen = rasterize(positions_, faces_, raster, &chunks_);
  const Eigen::Matrix4f m = camera.world_to_camera.cast<float>();

  tbb::enumerable_thread_specific<std::vector<std::pair<std::uint32_t, std::uint32_t>>> local;
  const auto vertices = static_cast<std::size_t>(positions_.rows());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices, 1 << 14), [&](const auto& range) {
    auto& out = local.local();
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      const Eigen::Vector3f c = m.topLeftCorner<3, 3>() * positions_.row(static_cast<Eigen::Index>(v)).transpose() +
                                m.topRightCorner<3, 1>();
      if (!(c.z() > raster.near)) continue;
      const long u = std::lround(camera.fx * c.x() / c.z() + camera.cx);
      const long w = std::lround(camera.fy * c.y() / c.z() + camera.cy);
      if (u < 0 || w < 0 || u >= camera.width || w >= camera.height) continue;
      const std::size_t p = static_cast<std::size_t>(w) * camera.width + u;
      if (seen.face[p] < 0) continue;
      const double tolerance = options_.depth_tolerance + options_.relative_tolerance * c.z();
      if (std::abs(seen.depth[p] - c.z()) > tolerance) continue;  // occluded (or off its own surface)
      const std::uint8_t* rgb = color.pixels.data() + p * 3;
      out.emplace_back(static_cast<std::uint32_t>(v), std::uint32_t{rgb[0]} | std::uint32_t{rgb[1]} << 8 | std::uint32_t{rgb[2]} << 16);
    }
  });
  std::size_t added = 0;
  for (auto& part : local) {
    added += part.size();
    samples_.insert(samples_.end(), part.begin(), part.end());
  }
  return added;
}

std::vector<std::array<std::uint8_t, 3>> MedianVertexColors::finish() const {
  const auto vertices = static_cast<std::size_t>(positions_.rows());
  // Counting sort by vertex: the samples of one vertex become one contiguous run.
  std::vector<std::uint32_t> start(vertices + 1, 0);
  for (const auto& s : samples_) ++start[s.first + 1];
  for (std::size_t v = 0; v < vertices; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> packed(samples_.size());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& s : samples_) packed[fill[s.first]++] = s.second;
  }
  std::vector<std::array<std::uint8_t, 3>> colors(vertices, options_.unseen);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices, 1 << 12), [&](const auto& range) {
    std::vector<std::uint8_t> channel;
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      const std::uint32_t b = start[v], e = start[v + 1];
      if (b == e) continue;
      for (int k = 0; k < 3; ++k) {
        channel.clear();
        for (std::uint32_t i = b; i < e; ++i) channel.push_back(static_cast<std::uint8_t>(packed[i] >> (8 * k)));
        auto mid = channel.begin() + static_cast<std::ptrdiff_t>(channel.size() / 2);
        std::nth_element(channel.begin(), mid, channel.end());
        colors[v][static_cast<std::size_t>(k)] = *mid;
      }
    }
  });
  return colors;
}

std::vector<bool> MedianVertexColors::seen_vertices() const {
  std::vector<bool> seen(static_cast<std::size_t>(positions_.rows()), false);
  for (const auto& s : samples_) seen[s.first] = true;
  return seen;
}

std::size_t MedianVertexColors::unseen_vertices() const {
  const auto seen = seen_vertices();
  return static_cast<std::size_t>(std::count(seen.begin(), seen.end(), false));
}

}  // namespace sm::algo
