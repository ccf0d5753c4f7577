#include "algorithms/tsdf_volume.hpp"

#include "algorithms/page_memory.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sm::algo {

namespace {

constexpr int B = TsdfVolume::kBlockSide;
static_assert(B == 8, "integrate() finds a voxel's block with >> 3");

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

Eigen::Vector3i block_of_voxel(const Eigen::Vector3i& g) {
  return {floor_div(g.x(), B), floor_div(g.y(), B), floor_div(g.z(), B)};
}

int local_index(int x, int y, int z) { return (z * B + y) * B + x; }

// Block coordinates packed 21 bits an axis (±2^20 blocks: ±84 km at 1 cm), so that a frame's
// blocks are plain integers to sort and deduplicate. Samples beyond that range are dropped.
constexpr std::int64_t kKeyHalf = std::int64_t{1} << 20;
bool packable(const Eigen::Vector3i& b) {
  return (b.array().cast<std::int64_t>() > -kKeyHalf).all() && (b.array().cast<std::int64_t>() < kKeyHalf).all();
}
std::uint64_t pack(const Eigen::Vector3i& b) {
  const auto u = [](int v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + kKeyHalf); };
  return u(b.z()) << 42 | u(b.y()) << 21 | u(b.x());
}
Eigen::Vector3i unpack(std::uint64_t k) {
  const auto s = [](std::uint64_t v) { return static_cast<int>(static_cast<std::int64_t>(v & ((1u << 21) - 1)) - kKeyHalf); };
  return {s(k), s(k >> 21), s(k >> 42)};
}

}  // namespace

std::string TsdfOptions::validate() const {
  if (!(voxel_size > 0) || !std::isfinite(voxel_size)) return "voxel size must be a positive number of metres";
  if (!(truncation >= voxel_size) || !std::isfinite(truncation)) return "truncation must be at least one voxel";
  if (!(min_depth >= 0) || !(max_depth > min_depth) || !std::isfinite(max_depth))
    return "depth range must satisfy 0 <= min < max (finite)";
  // Voxel coordinates are ints: keep the reachable space well inside their range.
  if (max_depth / voxel_size > 1.0e8) return "max depth is too many voxels away";
  if (!(max_weight >= 1)) return "max weight must be at least 1";
  if (threads < 0) return "threads must be >= 0";
  return {};
}

void TsdfVolume::ChunkDeleter::operator()(Block* p) const noexcept { page_deallocate(p, kChunkBlocks * sizeof(Block)); }

TsdfVolume::TsdfVolume(const TsdfOptions& options) : options_(options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument("TsdfOptions: " + e);
}

const TsdfVolume::Block* TsdfVolume::find(const Eigen::Vector3i& b) const {
  if (!packable(b)) return nullptr;
  auto it = index_.find(pack(b));
  return it == index_.end() ? nullptr : &block(it->second);
}

std::uint32_t TsdfVolume::add_block(const Eigen::Vector3i& b) {
  if (block_count_ % kChunkBlocks == 0)
    chunks_.emplace_back(static_cast<Block*>(page_allocate(kChunkBlocks * sizeof(Block))));
  const std::uint32_t i = block_count_++;
  keys_.push_back(b);
  for (Voxel& v : block(i).voxels) v = {1.0f, 0.0f};
  return i;
}

std::pair<float, float> TsdfVolume::voxel(const Eigen::Vector3i& g) const {
  const Eigen::Vector3i b = block_of_voxel(g);
  const Block* found = find(b);
  if (!found) return {0.0f, 0.0f};
  const Eigen::Vector3i l = g - b * B;
  const Voxel& v = found->voxels[local_index(l.x(), l.y(), l.z())];
  return {v.tsdf, v.weight};
}

TsdfIntegrationStats TsdfVolume::integrate(const DepthView& depth, const Camera& camera) {
  if (depth.width != camera.width || depth.height != camera.height ||
      depth.metres.size() != static_cast<std::size_t>(depth.width) * depth.height)
    throw std::invalid_argument("TsdfVolume::integrate: depth image size disagrees with the camera");
  const double h = options_.voxel_size, t = options_.truncation;
  const Eigen::Matrix3d R = camera.world_to_camera.topLeftCorner<3, 3>();
  const Eigen::Vector3d T = camera.world_to_camera.topRightCorner<3, 1>();
  const Eigen::Matrix3d Rt = R.transpose();  // camera → world
  const Eigen::Vector3d C = -Rt * T;         // camera centre in the world
  const int W = depth.width, H = depth.height;

  const int threads = options_.threads > 0 ? options_.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  TsdfIntegrationStats stats;

  // 0. Depths outside the range become 0 once, so the voxel loop tests one comparison.
  std::vector<float>& d_in = depth_scratch_;
  d_in.resize(depth.metres.size());
  const float lo = static_cast<float>(options_.min_depth), hi = static_cast<float>(options_.max_depth);
  std::size_t valid_pixels = 0;
  for (std::size_t p = 0; p < d_in.size(); ++p) {
    const float d = depth.metres[p];
    const bool ok = std::isfinite(d) && d >= lo && d <= hi && d > 0;
    d_in[p] = ok ? d : 0.0f;
    valid_pixels += ok;
  }
  stats.valid_pixels = valid_pixels;

  // 1. The blocks this frame reaches: along each pixel's ray, the band [d − t, d + t] (in camera
  //    z), sampled at half a block so that no block the band crosses is missed. Each row's
  //    blocks go into that row's list of packed keys, sorted and deduplicated afterwards.
  row_keys_.resize(static_cast<std::size_t>(H));
  const double step = std::min(0.5 * B * h, t);
  const int samples = static_cast<int>(std::ceil(2 * t / step));
  // In float, relative to the camera centre's voxel, so that magnitudes stay small (exact to
  // well under a voxel within the depth range).
  const Eigen::Vector3d c_voxels = C / h;
  const Eigen::Vector3d c_origin = c_voxels.array().round();
  if (!(c_origin.array().abs() < 1.0e9).all()) return stats;  // beyond int voxel coordinates: nothing to fuse
  const Eigen::Vector3i origin = c_origin.cast<int>();
  const Eigen::Vector3f c_rel = (c_voxels - c_origin).cast<float>();
  const Eigen::Matrix3f Rt_h = (Rt / h).cast<float>();
  const auto ft = static_cast<float>(t);
  const float z_step = 2 * ft / static_cast<float>(samples);
  arena.execute([&] {
    tbb::parallel_for(0, H, [&](int v) {
      auto& keys = row_keys_[static_cast<std::size_t>(v)];
      keys.clear();
      std::uint64_t last = ~std::uint64_t{0};
      const auto y = static_cast<float>((v - camera.cy) / camera.fy);
      for (int u = 0; u < W; ++u) {
        const float d = d_in[static_cast<std::size_t>(v) * W + u];
        if (d == 0.0f) continue;
        const Eigen::Vector3f ray = Rt_h * Eigen::Vector3f(static_cast<float>((u - camera.cx) / camera.fx), y, 1.0f);
        for (int s = 0; s <= samples; ++s) {
          const float z = d - ft + z_step * static_cast<float>(s);
          if (z <= 0) continue;
          const Eigen::Vector3f g = c_rel + ray * z;  // voxels from the camera's voxel
          // Nearest voxel, then its block (>> 3 is floor division by 8 in C++20).
          const Eigen::Vector3i b((origin.x() + static_cast<int>(std::floor(g.x() + 0.5f))) >> 3,
                                  (origin.y() + static_cast<int>(std::floor(g.y() + 0.5f))) >> 3,
                                  (origin.z() + static_cast<int>(std::floor(g.z() + 0.5f))) >> 3);
          if (!packable(b)) continue;
          const std::uint64_t key = pack(b);
          if (key == last) continue;  // neighbouring samples mostly share a block
          last = key;
          keys.push_back(key);
        }
      }
      std::sort(keys.begin(), keys.end());  // a row's blocks repeat: deduplicate them here, in parallel
      keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    });
  });
  std::vector<std::uint64_t>& frame_keys = keys_scratch_;
  frame_keys.clear();
  for (const auto& keys : row_keys_) frame_keys.insert(frame_keys.end(), keys.begin(), keys.end());
  tbb::parallel_sort(frame_keys.begin(), frame_keys.end());
  frame_keys.erase(std::unique(frame_keys.begin(), frame_keys.end()), frame_keys.end());
  std::vector<std::uint32_t>& touched = touched_scratch_;
  touched.clear();
  for (const std::uint64_t key : frame_keys) {
    auto [it, inserted] = index_.try_emplace(key, block_count_);
    if (inserted) {
      add_block(unpack(key));
      ++stats.new_blocks;
    }
    touched.push_back(it->second);
  }
  stats.touched_blocks = touched.size();

  // 2. Every voxel of those blocks: the projective distance at its pixel, averaged by weight.
  //    Voxels further than the truncation behind the surface are occluded: left alone. Camera
  //    coordinates advance by one column of R·h a voxel along x, so the inner loop is a few
  //    float operations and one depth lookup.
  const float inv_t = static_cast<float>(1.0 / t), neg_t = static_cast<float>(-t);
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  const float cx = static_cast<float>(camera.cx) + 0.5f, cy = static_cast<float>(camera.cy) + 0.5f;
  const float max_w = options_.max_weight;
  const auto fw = static_cast<float>(W), fh = static_cast<float>(H);
  const Eigen::Vector3f step_x = (R.col(0) * h).cast<float>();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, touched.size(), 8), [&](const auto& range) {
      for (std::size_t n = range.begin(); n != range.end(); ++n) {
        Voxel* voxels = block(touched[n]).voxels;
        const Eigen::Vector3d base = (keys_[touched[n]] * B).cast<double>() * h;
        for (int z = 0; z < B; ++z)
          for (int y = 0; y < B; ++y) {
            const Eigen::Vector3f row = (R * (base + Eigen::Vector3d(0, y, z) * h) + T).cast<float>();
            Voxel* out = voxels + local_index(0, y, z);
            for (int x = 0; x < B; ++x) {
              const Eigen::Vector3f c = row + step_x * static_cast<float>(x);
              if (!(c.z() > 0.0f)) continue;
              const float iz = 1.0f / c.z();
              // +0.5 then truncation: the nearest pixel (bounds checked in float, before the cast).
              const float pu = fx * c.x() * iz + cx, pv = fy * c.y() * iz + cy;
              if (!(pu >= 0.0f && pv >= 0.0f && pu < fw && pv < fh)) continue;
              const int iu = static_cast<int>(pu), iv = static_cast<int>(pv);
              const float d = d_in[static_cast<std::size_t>(iv) * W + iu];
              if (d == 0.0f) continue;
              const float sdf = d - c.z();
              if (sdf < neg_t) continue;
              const float value = std::min(1.0f, sdf * inv_t);
              Voxel& vx = out[x];
              const float w = vx.weight;
              vx.tsdf = (vx.tsdf * w + value) / (w + 1.0f);
              vx.weight = std::min(w + 1.0f, max_w);
            }
          }
      }
    });
  });
  return stats;
}

MarchingCubesResult TsdfVolume::extract_mesh() const {
  if (block_count_ == 0) return {};
  Eigen::Vector3i lo = keys_.front(), hi = keys_.front();
  for (const auto& b : keys_) {
    lo = lo.cwiseMin(b);
    hi = hi.cwiseMax(b);
  }
  MarchingCubesOptions mc;
  mc.voxel_size = options_.voxel_size;
  mc.origin = (lo * B).cast<double>() * options_.voxel_size;
  mc.dims = (hi - lo + Eigen::Vector3i::Ones()) * B + Eigen::Vector3i::Ones();
  mc.block_size = B;
  std::vector<Eigen::Vector3i> relative(keys_.size());
  for (std::size_t i = 0; i < keys_.size(); ++i) relative[i] = keys_[i] - lo;

  const float unknown = std::numeric_limits<float>::quiet_NaN();
  const auto sample = [&](std::size_t, const Eigen::Vector3i& block, std::span<float> out) {
    // A block's (B+1)³ samples reach one voxel into its +x, +y, +z neighbours.
    const Eigen::Vector3i absolute = block + lo;
    const Block* near[2][2][2];
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) near[dz][dy][dx] = find(absolute + Eigen::Vector3i(dx, dy, dz));
    std::size_t o = 0;
    for (int z = 0; z <= B; ++z)
      for (int y = 0; y <= B; ++y)
        for (int x = 0; x <= B; ++x, ++o) {
          const Block* b = near[z / B][y / B][x / B];
          if (!b) {
            out[o] = unknown;
            continue;
          }
          const Voxel& v = b->voxels[local_index(x % B, y % B, z % B)];
          out[o] = v.weight > 0 ? v.tsdf : unknown;
        }
  };
  return marching_cubes(mc, relative, sample);
}

}  // namespace sm::algo
