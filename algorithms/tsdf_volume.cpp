#include "algorithms/tsdf_volume.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_set>

namespace sm::algo {

namespace {

constexpr int B = TsdfVolume::kBlockSide;

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

Eigen::Vector3i block_of_voxel(const Eigen::Vector3i& g) {
  return {floor_div(g.x(), B), floor_div(g.y(), B), floor_div(g.z(), B)};
}

int local_index(int x, int y, int z) { return (z * B + y) * B + x; }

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

TsdfVolume::TsdfVolume(const TsdfOptions& options) : options_(options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument("TsdfOptions: " + e);
}

const TsdfVolume::Block* TsdfVolume::find(const Eigen::Vector3i& b) const {
  auto it = index_.find(b);
  return it == index_.end() ? nullptr : &blocks_[it->second];
}

std::pair<float, float> TsdfVolume::voxel(const Eigen::Vector3i& g) const {
  const Eigen::Vector3i b = block_of_voxel(g);
  const Block* block = find(b);
  if (!block) return {0.0f, 0.0f};
  const Eigen::Vector3i l = g - b * B;
  const int i = local_index(l.x(), l.y(), l.z());
  return {block->tsdf[i], block->weight[i]};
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
  const auto valid = [&](float d) { return std::isfinite(d) && d >= options_.min_depth && d <= options_.max_depth; };

  const int threads = options_.threads > 0 ? options_.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  TsdfIntegrationStats stats;

  // 1. The blocks this frame reaches: along each pixel's ray, the band [d − t, d + t] (in camera
  //    z), sampled at half a block so that no block the band crosses is missed.
  using KeySet = std::unordered_set<Eigen::Vector3i, KeyHash>;
  tbb::enumerable_thread_specific<KeySet> local_keys;
  tbb::enumerable_thread_specific<std::size_t> local_valid(0);
  const double step = std::min(0.5 * B * h, t);
  const int samples = static_cast<int>(std::ceil(2 * t / step));
  arena.execute([&] {
    tbb::parallel_for(0, depth.height, [&](int v) {
      KeySet& keys = local_keys.local();
      Eigen::Vector3i last(std::numeric_limits<int>::min(), 0, 0);
      for (int u = 0; u < depth.width; ++u) {
        const float d = depth.metres[static_cast<std::size_t>(v) * depth.width + u];
        if (!valid(d)) continue;
        ++local_valid.local();
        const Eigen::Vector3d ray = Rt * Eigen::Vector3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
        for (int s = 0; s <= samples; ++s) {
          const double z = d - t + 2 * t * s / samples;
          if (z <= 0) continue;
          const Eigen::Vector3d p = C + ray * z;
          const Eigen::Vector3i g((p / h).array().round().cast<int>());
          const Eigen::Vector3i b = block_of_voxel(g);
          if (b == last) continue;  // neighbouring samples mostly share a block: skip the hash
          last = b;
          keys.insert(b);
        }
      }
    });
  });
  for (std::size_t n : local_valid) stats.valid_pixels += n;
  std::vector<std::uint32_t> touched;
  {
    KeySet all;
    for (auto& keys : local_keys) all.merge(keys);
    touched.reserve(all.size());
    for (const auto& b : all) {
      auto [it, inserted] = index_.try_emplace(b, static_cast<std::uint32_t>(blocks_.size()));
      if (inserted) {
        keys_.push_back(b);
        Block& fresh = blocks_.emplace_back();
        std::fill(std::begin(fresh.tsdf), std::end(fresh.tsdf), 1.0f);
        std::fill(std::begin(fresh.weight), std::end(fresh.weight), 0.0f);
        ++stats.new_blocks;
      }
      touched.push_back(it->second);
    }
  }
  stats.touched_blocks = touched.size();

  // 2. Every voxel of those blocks: the projective distance at its pixel, averaged by weight.
  //    Voxels further than the truncation behind the surface are occluded: left alone.
  const float inv_t = static_cast<float>(1.0 / t);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, touched.size(), 4), [&](const auto& range) {
      for (std::size_t n = range.begin(); n != range.end(); ++n) {
        Block& block = blocks_[touched[n]];
        const Eigen::Vector3i base = keys_[touched[n]] * B;
        for (int z = 0; z < B; ++z)
          for (int y = 0; y < B; ++y)
            for (int x = 0; x < B; ++x) {
              const Eigen::Vector3d world = (base + Eigen::Vector3i(x, y, z)).cast<double>() * h;
              const Eigen::Vector3d c = R * world + T;
              if (c.z() <= 0) continue;
              const double pu = camera.fx * c.x() / c.z() + camera.cx, pv = camera.fy * c.y() / c.z() + camera.cy;
              const long iu = std::lround(pu), iv = std::lround(pv);
              if (iu < 0 || iv < 0 || iu >= depth.width || iv >= depth.height) continue;
              const float d = depth.metres[static_cast<std::size_t>(iv) * depth.width + iu];
              if (!valid(d)) continue;
              const float sdf = static_cast<float>(d - c.z());
              if (sdf < -options_.truncation) continue;
              const float value = std::min(1.0f, sdf * inv_t);
              const int i = local_index(x, y, z);
              const float w = block.weight[i];
              block.tsdf[i] = (block.tsdf[i] * w + value) / (w + 1.0f);
              block.weight[i] = std::min(w + 1.0f, options_.max_weight);
            }
      }
    });
  });
  return stats;
}

MarchingCubesResult TsdfVolume::extract_mesh() const {
  if (blocks_.empty()) return {};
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
          const int i = local_index(x % B, y % B, z % B);
          out[o] = b->weight[i] > 0 ? b->tsdf[i] : unknown;
        }
  };
  return marching_cubes(mc, relative, sample);
}

}  // namespace sm::algo
