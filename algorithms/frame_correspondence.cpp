#include "algorithms/frame_correspondence.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sm::algo {

FrameCorrespondence::FrameCorrespondence(int width, int height, std::span<const std::int32_t> vertex_at_pixel)
    : width_(width), height_(height) {
  if (width < 0 || height < 0 || width > 16384 || height > 16384 ||
      vertex_at_pixel.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("FrameCorrespondence: the map is not width × height (sides up to 16384)");
  row_begin_.reserve(static_cast<std::size_t>(height) + 1);
  for (int y = 0; y < height; ++y) {
    row_begin_.push_back(static_cast<std::uint32_t>(run_vertex_.size()));
    const std::int32_t* row = vertex_at_pixel.data() + static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x)
      if (x == 0 || row[x] != row[x - 1]) {
        run_start_.push_back(static_cast<std::uint16_t>(x));
        run_vertex_.push_back(row[x] < 0 ? -1 : row[x]);
      }
  }
  row_begin_.push_back(static_cast<std::uint32_t>(run_vertex_.size()));
  run_start_.shrink_to_fit();
  run_vertex_.shrink_to_fit();
}

std::int32_t FrameCorrespondence::vertex_at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return -1;
  const auto first = run_start_.begin() + row_begin_[static_cast<std::size_t>(y)];
  const auto last = run_start_.begin() + row_begin_[static_cast<std::size_t>(y) + 1];
  // The last run starting at or before x (the first run of a row starts at 0).
  const auto it = std::upper_bound(first, last, static_cast<std::uint16_t>(x)) - 1;
  return run_vertex_[static_cast<std::size_t>(it - run_start_.begin())];
}

std::vector<std::int32_t> FrameCorrespondence::decode() const {
  std::vector<std::int32_t> out(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  for (int y = 0; y < height_; ++y) {
    const std::size_t b = row_begin_[static_cast<std::size_t>(y)], e = row_begin_[static_cast<std::size_t>(y) + 1];
    std::int32_t* row = out.data() + static_cast<std::size_t>(y) * width_;
    for (std::size_t r = b; r < e; ++r) {
      const int x1 = r + 1 < e ? run_start_[r + 1] : width_;
      std::fill(row + run_start_[r], row + x1, run_vertex_[r]);
    }
  }
  return out;
}

std::vector<std::uint32_t> FrameCorrespondence::visible_vertices() const {
  std::vector<std::uint32_t> out;
  out.reserve(run_vertex_.size());
  for (const std::int32_t v : run_vertex_)
    if (v >= 0) out.push_back(static_cast<std::uint32_t>(v));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::size_t FrameCorrespondence::bytes() const {
  return sizeof(*this) + row_begin_.capacity() * sizeof(std::uint32_t) + run_start_.capacity() * sizeof(std::uint16_t) +
         run_vertex_.capacity() * sizeof(std::int32_t);
}

CorrespondenceCache::CorrespondenceCache(const PositionsView& positions, const FacesView& faces,
                                         std::span<const Camera> cameras, const CorrespondenceOptions& options,
                                         const std::function<void(std::size_t, std::size_t)>& progress) {
  const FaceChunks chunks = chunk_faces(positions, faces);
  frames_.reserve(cameras.size());
  const auto vertices = static_cast<std::size_t>(positions.rows());
  std::vector<std::uint32_t> count(vertices + 1, 0);
  std::vector<std::vector<std::uint32_t>> visible(cameras.size());
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    RasterOptions raster;
    raster.camera = cameras[i];
    raster.near = options.near;
    raster.cull_back_faces = options.cull_back_faces;
    if (auto e = raster.validate(); !e.empty())
      throw std::invalid_argument("CorrespondenceCache: camera " + std::to_string(i) + ": " + e);
    const RasterResult seen = rasterize(positions, faces, raster, &chunks);
    const auto map = vertex_at_pixels(seen, positions, faces, raster.camera);
    frames_.emplace_back(raster.camera.width, raster.camera.height, map);
    visible[i] = frames_.back().visible_vertices();
    for (const std::uint32_t v : visible[i]) ++count[v + 1];
    if (progress) progress(i + 1, cameras.size());
  }
  // Per vertex, its frames: counting sort of the (frame, vertex) pairs by vertex.
  for (std::size_t v = 0; v < vertices; ++v) count[v + 1] += count[v];
  vertex_begin_ = count;
  vertex_frames_.resize(count[vertices]);
  for (std::size_t i = 0; i < visible.size(); ++i)
    for (const std::uint32_t v : visible[i]) vertex_frames_[count[v]++] = static_cast<std::uint32_t>(i);
}

std::span<const std::uint32_t> CorrespondenceCache::frames_seeing(std::uint32_t vertex) const {
  if (static_cast<std::size_t>(vertex) + 1 >= vertex_begin_.size()) return {};
  return std::span(vertex_frames_).subspan(vertex_begin_[vertex], vertex_begin_[vertex + 1] - vertex_begin_[vertex]);
}

std::size_t CorrespondenceCache::bytes() const {
  std::size_t n = vertex_begin_.capacity() * 4 + vertex_frames_.capacity() * 4;
  for (const auto& f : frames_) n += f.bytes();
  return n;
}

}  // namespace sm::algo
