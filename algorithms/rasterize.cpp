#include "algorithms/rasterize.hpp"

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>

// Using chunks of another mesh is a caller's bug.
#define SM_RASTER_CHECK(cond) \
  do {                        \
    if (!(cond)) std::abort(); \
  } while (false)

namespace sm::algo {

namespace {

struct ScreenVertex {
  float x, y, inv_z;  // pixel coordinates and 1 / camera depth; inv_z <= 0: not drawable
  std::uint32_t outside;  // bit per image side the vertex lies beyond (and bit 4: not drawable)
};

// Integer ceil / floor without libm calls (the baseline x86-64 target has no SSE4.1 rounding).
inline int ceil_int(float v) {
  const int i = static_cast<int>(v);
  return i + (v > static_cast<float>(i));
}
inline int floor_int(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

// Depth and face packed so that one integer minimum keeps the nearest surface: positive
// floats order like their bit patterns.
using Packed = std::uint64_t;
constexpr Packed kEmpty = std::numeric_limits<Packed>::max();
inline Packed pack(float z, std::uint32_t face) {
  std::uint32_t bits;
  std::memcpy(&bits, &z, 4);
  return (Packed{bits} << 32) | face;
}

std::vector<ScreenVertex> project(const PositionsView& p, const RasterOptions& o) {
  const Eigen::Matrix4f m = o.camera.world_to_camera.cast<float>();
  const float fx = static_cast<float>(o.camera.fx), fy = static_cast<float>(o.camera.fy);
  const float cx = static_cast<float>(o.camera.cx), cy = static_cast<float>(o.camera.cy);
  const float near = static_cast<float>(o.near), far = static_cast<float>(o.far);
  const float max_x = static_cast<float>(o.camera.width - 1), max_y = static_cast<float>(o.camera.height - 1);
  std::vector<ScreenVertex> out(static_cast<std::size_t>(p.rows()));
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, p.rows(), 1 << 14), [&](const auto& range) {
    for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
      const Eigen::Vector3f c = m.topLeftCorner<3, 3>() * p.row(i).transpose() + m.topRightCorner<3, 1>();
      if (!(c.z() >= near && c.z() <= far)) {
        out[static_cast<std::size_t>(i)] = {0, 0, -1, 16u};
        continue;
      }
      const float iz = 1.0f / c.z();
      const float sx = fx * c.x() * iz + cx, sy = fy * c.y() * iz + cy;
      const std::uint32_t outside = (sx < 0 ? 1u : 0u) | (sx > max_x ? 2u : 0u) | (sy < 0 ? 4u : 0u) | (sy > max_y ? 8u : 0u);
      out[static_cast<std::size_t>(i)] = {sx, sy, iz, outside};
    }
  });
  return out;
}

// Draws faces [begin, end) into `buffer` (width × height packed depths).
void draw(const std::vector<ScreenVertex>& sv, const FacesView& faces, std::size_t begin, std::size_t end,
          const RasterOptions& o, std::vector<Packed>& buffer) {
  const int w = o.camera.width, h = o.camera.height;
  for (std::size_t f = begin; f < end; ++f) {
    const auto fi = static_cast<Eigen::Index>(f);
    const ScreenVertex& a = sv[faces(fi, 0)];
    const ScreenVertex& b = sv[faces(fi, 1)];
    const ScreenVertex& c = sv[faces(fi, 2)];
    // Off to one side of the image, or reaching behind the near plane: nothing to draw.
    if ((a.outside & b.outside & c.outside) != 0 || ((a.outside | b.outside | c.outside) & 16u)) continue;
    const float min_x = std::min({a.x, b.x, c.x}), max_x = std::max({a.x, b.x, c.x});
    const float min_y = std::min({a.y, b.y, c.y}), max_y = std::max({a.y, b.y, c.y});
    int x0 = ceil_int(min_x), x1 = floor_int(max_x);
    int y0 = ceil_int(min_y), y1 = floor_int(max_y);
    x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, w - 1), y1 = std::min(y1, h - 1);
    if (x0 > x1 || y0 > y1) continue;  // covers no pixel centre: most triangles of a dense mesh
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    // With y pointing down, a face counter-clockwise seen from the camera has negative area.
    if (area == 0 || (o.cull_back_faces && area > 0)) continue;
    const float inv_area = 1.0f / area;
    // The edge functions are affine in x: evaluated exactly at the row's first pixel, then
    // stepped by their x-derivative (b.y − c.y, …) along the row.
    const float d0 = b.y - c.y, d1 = c.y - a.y, d2 = a.y - b.y;
    const float px0 = static_cast<float>(x0);
    for (int y = y0; y <= y1; ++y) {
      const float py = static_cast<float>(y);
      float e0 = (b.x - px0) * (c.y - py) - (b.y - py) * (c.x - px0);
      float e1 = (c.x - px0) * (a.y - py) - (c.y - py) * (a.x - px0);
      float e2 = (a.x - px0) * (b.y - py) - (a.y - py) * (b.x - px0);
      Packed* row = buffer.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
      for (int x = x0; x <= x1; ++x, e0 += d0, e1 += d1, e2 += d2) {
        const float w0 = e0 * inv_area, w1 = e1 * inv_area, w2 = e2 * inv_area;
        // Top-left fill rule approximated by a tiny tolerance: shared edges are drawn by one of
        // their triangles or both, never by neither.
        if (w0 < -1e-6f || w1 < -1e-6f || w2 < -1e-6f) continue;
        const float inv_z = w0 * a.inv_z + w1 * b.inv_z + w2 * c.inv_z;
        const Packed candidate = pack(1.0f / inv_z, static_cast<std::uint32_t>(f));
        if (candidate < row[x]) row[x] = candidate;
      }
    }
  }
}

// Z-buffers kept for the next rasterization: one call holds a buffer alone (taken while it
// draws, given back when it has merged), so calls on other threads never share one.
std::mutex buffer_pool_mutex;
std::vector<std::unique_ptr<std::vector<Packed>>> buffer_pool;
std::vector<Packed>* take_buffer() {
  std::lock_guard lock(buffer_pool_mutex);
  if (buffer_pool.empty()) return new std::vector<Packed>();
  std::vector<Packed>* b = buffer_pool.back().release();
  buffer_pool.pop_back();
  return b;
}
void give_back(std::vector<Packed>* b) {
  std::lock_guard lock(buffer_pool_mutex);
  buffer_pool.emplace_back(b);
  // A few frames' worth stays; more would be memory held for nothing.
  if (buffer_pool.size() > 8) buffer_pool.erase(buffer_pool.begin());
}

// Whether any part of `box` can project into the image in front of the near plane.
bool box_visible(const Eigen::AlignedBox3f& box, const RasterOptions& o) {
  const Eigen::Matrix4f m = o.camera.world_to_camera.cast<float>();
  const float w = static_cast<float>(o.camera.width), h = static_cast<float>(o.camera.height);
  std::uint32_t all = 31u;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3f corner = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(k));
    const Eigen::Vector3f c = m.topLeftCorner<3, 3>() * corner + m.topRightCorner<3, 1>();
    std::uint32_t outside = 0;
    if (c.z() < static_cast<float>(o.near)) {
      outside = 16u;
    } else {
      const float sx = static_cast<float>(o.camera.fx) * c.x() / c.z() + static_cast<float>(o.camera.cx);
      const float sy = static_cast<float>(o.camera.fy) * c.y() / c.z() + static_cast<float>(o.camera.cy);
      outside = (sx < -1 ? 1u : 0u) | (sx > w ? 2u : 0u) | (sy < -1 ? 4u : 0u) | (sy > h ? 8u : 0u);
    }
    all &= outside;
    if (all == 0) return true;
  }
  return false;
}

}  // namespace

FaceChunks chunk_faces(const PositionsView& positions, const FacesView& faces, std::size_t chunk_size) {
  FaceChunks chunks;
  chunks.chunk_size = std::max<std::size_t>(chunk_size, 1);
  const std::size_t nf = static_cast<std::size_t>(faces.rows());
  chunks.bounds.resize((nf + chunks.chunk_size - 1) / chunks.chunk_size);
  tbb::parallel_for(std::size_t{0}, chunks.bounds.size(), [&](std::size_t i) {
    Eigen::AlignedBox3f box;
    for (std::size_t f = i * chunks.chunk_size; f < std::min(nf, (i + 1) * chunks.chunk_size); ++f)
      for (int k = 0; k < 3; ++k) box.extend(positions.row(faces(static_cast<Eigen::Index>(f), k)).transpose());
    chunks.bounds[i] = box;
  });
  return chunks;
}

std::string RasterOptions::validate() const {
  if (!(camera.fx > 0 && camera.fy > 0 && std::isfinite(camera.cx) && std::isfinite(camera.cy)))
    return "camera focal lengths must be positive and the principal point finite";
  if (camera.width <= 0 || camera.height <= 0 || camera.width > 16384 || camera.height > 16384)
    return "image size must be 1 … 16384 pixels a side";
  if (!(near > 0 && far > near)) return "need 0 < near < far";
  if (!camera.world_to_camera.allFinite()) return "camera pose is not finite";
  if (threads < 0) return "threads must be 0 (all) or positive";
  return {};
}

RasterResult rasterize(const PositionsView& positions, const FacesView& faces, const RasterOptions& options,
                       const FaceChunks* chunks) {
  const int w = options.camera.width, h = options.camera.height;
  const std::size_t pixels = static_cast<std::size_t>(w) * h;
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  // One z-buffer per worker thread, merged by minimum: no locks in the inner loop, and the result
  // does not depend on scheduling (the minimum is unique). The faces are dealt out in runs of
  // chunks as the threads ask for them: a static split by face index left one thread with the
  // visible half of the room and the other idle.
  // The buffers are each thread's own and kept from call to call (a frame's 1296 × 968 buffer is
  // 10 MB: allocated afresh, its pages faulted in cost more than drawing into it).
  std::vector<std::vector<Packed>*> buffers(static_cast<std::size_t>(threads), nullptr);
  RasterResult r;
  r.width = w;
  r.height = h;
  r.depth.assign(pixels, 0.0f);
  r.face.assign(pixels, -1);
  arena.execute([&] {
    const auto screen = project(positions, options);
    const std::size_t nf = static_cast<std::size_t>(faces.rows());
    const auto buffer_of_this_thread = [&]() -> std::vector<Packed>& {
      auto& buffer = buffers[static_cast<std::size_t>(tbb::this_task_arena::current_thread_index())];
      if (!buffer) {
        buffer = take_buffer();
        buffer->assign(pixels, kEmpty);
      }
      return *buffer;
    };
    if (chunks) {
      SM_RASTER_CHECK(chunks->bounds.size() * chunks->chunk_size >= nf);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks->bounds.size(), 16), [&](const auto& range) {
        std::vector<Packed>* buffer = nullptr;
        for (std::size_t chunk = range.begin(); chunk != range.end(); ++chunk) {
          if (!box_visible(chunks->bounds[chunk], options)) continue;
          if (!buffer) buffer = &buffer_of_this_thread();
          draw(screen, faces, chunk * chunks->chunk_size, std::min(nf, (chunk + 1) * chunks->chunk_size), options, *buffer);
        }
      });
    } else {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nf, 8192), [&](const auto& range) {
        draw(screen, faces, range.begin(), range.end(), options, buffer_of_this_thread());
      });
    }
    tbb::parallel_for(0, h, [&](int y) {
      for (std::size_t i = static_cast<std::size_t>(y) * w, end = i + static_cast<std::size_t>(w); i < end; ++i) {
        Packed best = kEmpty;
        for (const auto* b : buffers)
          if (b) best = std::min(best, (*b)[i]);
        if (best == kEmpty) continue;
        const std::uint32_t bits = static_cast<std::uint32_t>(best >> 32);
        std::memcpy(&r.depth[i], &bits, 4);
        r.face[i] = static_cast<std::int32_t>(best & 0xFFFFFFFFu);
      }
    });
  });
  for (auto* b : buffers)
    if (b) give_back(b);
  return r;
}

Eigen::Vector3f barycentric_at(const RasterResult& result, const PositionsView& positions, const FacesView& faces,
                               const Camera& camera, int x, int y) {
  const std::int32_t f = result.face[static_cast<std::size_t>(y) * result.width + x];
  if (f < 0) return Eigen::Vector3f::Zero();
  // Intersect the pixel's ray with the face's plane, in camera space.
  const Eigen::Matrix4f m = camera.world_to_camera.cast<float>();
  Eigen::Vector3f v[3];
  for (int k = 0; k < 3; ++k)
    v[k] = m.topLeftCorner<3, 3>() * positions.row(faces(f, k)).transpose() + m.topRightCorner<3, 1>();
  const Eigen::Vector3f ray((static_cast<float>(x) - static_cast<float>(camera.cx)) / static_cast<float>(camera.fx),
                            (static_cast<float>(y) - static_cast<float>(camera.cy)) / static_cast<float>(camera.fy), 1.0f);
  const Eigen::Vector3f e1 = v[1] - v[0], e2 = v[2] - v[0];
  const Eigen::Vector3f pv = ray.cross(e2);
  const float det = e1.dot(pv);
  if (std::fabs(det) < 1e-20f) return Eigen::Vector3f(1, 0, 0);
  const Eigen::Vector3f tv = -v[0];
  const float u = tv.dot(pv) / det;
  const float w = ray.dot(tv.cross(e1)) / det;
  return Eigen::Vector3f(1 - u - w, u, w);
}

std::vector<std::int32_t> vertex_at_pixels(const RasterResult& result, const PositionsView& positions,
                                           const FacesView& faces, const Camera& camera) {
  std::vector<std::int32_t> out(result.face.size(), -1);
  tbb::parallel_for(0, result.height, [&](int y) {
    for (int x = 0; x < result.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * result.width + x;
      const std::int32_t f = result.face[i];
      if (f < 0) continue;
      const Eigen::Vector3f b = barycentric_at(result, positions, faces, camera, x, y);
      int k = 0;
      if (b[1] > b[k]) k = 1;
      if (b[2] > b[k]) k = 2;
      out[i] = static_cast<std::int32_t>(faces(f, k));
    }
  });
  return out;
}

}  // namespace sm::algo
