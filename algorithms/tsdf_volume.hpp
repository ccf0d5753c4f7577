#pragma once
// Truncated signed distance fusion of depth images (paper §4.1; spec/reconstruction.md REC-1 …)
// over a sparse grid of voxel blocks: only the blocks within the truncation band of some observed
// depth exist, kept in a hash map keyed by block coordinate, so a room at 1 cm costs memory in
// proportion to its surface, never its volume.
//
// Voxel g = (i, j, k) (any integers) has its centre at voxel_size · g. Block b holds the voxels
// 8·b + [0, 8)³. A voxel stores the distance to the surface along the camera's axis, divided by
// the truncation and clamped to [-1, 1], and the number of observations (weight; 0 = unknown).
//
// Distances are projective (depth − camera z at the voxel's pixel), the usual choice of
// KinectFusion / Open3D: exact enough within the band, and one lookup per voxel.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "algorithms/marching_cubes.hpp"
#include "algorithms/rasterize.hpp"  // Camera

namespace sm::algo {

struct TsdfOptions {
  double voxel_size = 0.01;    // metres
  double truncation = 0.04;    // metres; at least one voxel
  double min_depth = 0.1;      // metres; depths outside [min, max] are ignored
  double max_depth = 4.0;
  float max_weight = 64.0f;    // weights saturate here, so a long sequence still adapts
  int threads = 0;             // 0: as many as the machine has; the result never depends on it

  std::string validate() const;  // empty when valid
};

// A depth image in metres (0 or non-finite: no measurement), row-major.
struct DepthView {
  int width = 0, height = 0;
  std::span<const float> metres;
};

struct TsdfIntegrationStats {
  std::size_t valid_pixels = 0;     // depths within the range
  std::size_t touched_blocks = 0;   // blocks updated by this frame
  std::size_t new_blocks = 0;       // of those, allocated by this frame
};

struct TsdfMesh {
  MarchingCubesResult mesh;  // positions (world, metres) and faces; normals point to free space
};

class TsdfVolume {
 public:
  static constexpr int kBlockSide = 8;
  static constexpr int kBlockVoxels = kBlockSide * kBlockSide * kBlockSide;

  // Throws std::invalid_argument when options.validate() is not empty (a caller's bug).
  explicit TsdfVolume(const TsdfOptions& options);

  // Fuses one depth image seen by `camera` (its intrinsics must match the image size;
  // camera.world_to_camera is the inverse of the camera-to-world pose). Throws
  // std::invalid_argument when the image size disagrees with the camera.
  TsdfIntegrationStats integrate(const DepthView& depth, const Camera& camera);

  // The zero level set by marching cubes, block by block; cells touching an unobserved voxel
  // give nothing, so holes stay holes rather than closing up with invented surface.
  MarchingCubesResult extract_mesh() const;

  std::size_t block_count() const { return block_count_; }
  const TsdfOptions& options() const { return options_; }

  // One voxel's state, for tests: {tsdf (× truncation = metres), weight}; weight 0 when unknown.
  std::pair<float, float> voxel(const Eigen::Vector3i& g) const;

 private:
  // A voxel's distance and weight side by side: the integration loop reads and writes both, so
  // one cache line serves eight voxels. A block is 4 KiB, one page.
  struct Voxel {
    float tsdf, weight;
  };
  struct Block {
    Voxel voxels[kBlockVoxels];
  };
  // Blocks live in fixed chunks of kChunkBlocks (2 MiB, huge-page advised), so allocating more
  // never moves or copies the blocks already fused (a growing vector would copy them all).
  static constexpr std::size_t kChunkBlocks = 512;
  struct ChunkDeleter {
    void operator()(Block* p) const noexcept;
  };
  using Chunk = std::unique_ptr<Block[], ChunkDeleter>;

  Block& block(std::uint32_t i) { return chunks_[i / kChunkBlocks][i % kChunkBlocks]; }
  const Block& block(std::uint32_t i) const { return chunks_[i / kChunkBlocks][i % kChunkBlocks]; }
  const Block* find(const Eigen::Vector3i& b) const;
  std::uint32_t add_block(const Eigen::Vector3i& b);

  TsdfOptions options_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;  // packed block coordinate → block index
  std::vector<Eigen::Vector3i> keys_;                       // block i's coordinate
  std::vector<Chunk> chunks_;
  std::uint32_t block_count_ = 0;
  // Per-frame scratch kept between frames: fresh pages cost more than the work on them.
  std::vector<float> depth_scratch_;
  std::vector<std::uint64_t> keys_scratch_;
  std::vector<std::uint32_t> touched_scratch_;
  std::vector<std::vector<std::uint64_t>> row_keys_;  // per image row
};

}  // namespace sm::algo
