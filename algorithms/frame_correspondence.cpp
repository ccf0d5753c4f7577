#include "algorithms/frame_correspondence.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sm::algo {

namespace {

void put_varint(std::vector<std::uint8_t>& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<std::uint8_t>(v));
}

std::uint64_t get_varint(const std::uint8_t*& p) {
  std::uint64_t v = 0;
  for (int shift = 0;; shift += 7) {
    const std::uint8_t b = *p++;
    v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
    if (!(b & 0x80)) return v;
  }
}

std::uint64_t zigzag(std::int64_t v) { return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63); }
std::int64_t unzigzag(std::uint64_t v) { return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1); }

}  // namespace

FrameCorrespondence::FrameCorrespondence(int width, int height, std::span<const std::int32_t> vertex_at_pixel)
    : width_(width), height_(height) {
  if (width < 0 || height < 0 || width > 16384 || height > 16384 ||
      vertex_at_pixel.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("FrameCorrespondence: the map is not width × height (sides up to 16384)");
  row_begin_.reserve(static_cast<std::size_t>(height) + 1);
  for (int y = 0; y < height; ++y) {
    row_begin_.push_back(static_cast<std::uint32_t>(bytes_.size()));
    const std::int32_t* row = vertex_at_pixel.data() + static_cast<std::size_t>(y) * width;
    std::int64_t previous = -1;
    for (int x = 0; x < width;) {
      const std::int32_t v = row[x] < 0 ? -1 : row[x];
      int end = x + 1;
      while (end < width && (row[end] < 0 ? -1 : row[end]) == v) ++end;
      put_varint(bytes_, zigzag(v - previous));
      put_varint(bytes_, static_cast<std::uint64_t>(end - x));
      previous = v;
      ++runs_;
      x = end;
    }
  }
  row_begin_.push_back(static_cast<std::uint32_t>(bytes_.size()));
  bytes_.shrink_to_fit();
}

template <typename Fn>
void FrameCorrespondence::for_each_run(int y, Fn&& fn) const {
  const std::uint8_t* p = bytes_.data() + row_begin_[static_cast<std::size_t>(y)];
  const std::uint8_t* end = bytes_.data() + row_begin_[static_cast<std::size_t>(y) + 1];
  std::int64_t vertex = -1;
  int x = 0;
  while (p < end) {
    vertex += unzigzag(get_varint(p));
    const int length = static_cast<int>(get_varint(p));
    if (!fn(x, length, static_cast<std::int32_t>(vertex))) return;
    x += length;
  }
}

std::int32_t FrameCorrespondence::vertex_at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return -1;
  std::int32_t found = -1;
  for_each_run(y, [&](int first, int length, std::int32_t vertex) {
    if (x >= first + length) return true;
    found = vertex;
    return false;
  });
  return found;
}

void FrameCorrespondence::decode_row(int y, std::span<std::int32_t> out) const {
  if (y < 0 || y >= height_ || out.size() != static_cast<std::size_t>(width_))
    throw std::invalid_argument("FrameCorrespondence::decode_row: no such row, or the output is not one row");
  for_each_run(y, [&](int first, int length, std::int32_t vertex) {
    std::fill_n(out.begin() + first, length, vertex);
    return true;
  });
}

std::vector<std::int32_t> FrameCorrespondence::decode() const {
  std::vector<std::int32_t> out(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  for (int y = 0; y < height_; ++y)
    decode_row(y, std::span(out).subspan(static_cast<std::size_t>(y) * width_, static_cast<std::size_t>(width_)));
  return out;
}

std::vector<std::uint32_t> FrameCorrespondence::visible_vertices() const {
  std::vector<std::uint32_t> out;
  out.reserve(runs_);
  for (int y = 0; y < height_; ++y)
    for_each_run(y, [&](int, int, std::int32_t vertex) {
      if (vertex >= 0) out.push_back(static_cast<std::uint32_t>(vertex));
      return true;
    });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::size_t FrameCorrespondence::bytes() const {
  return sizeof(*this) + row_begin_.capacity() * sizeof(std::uint32_t) + bytes_.capacity();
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
