#pragma once
// Marching cubes over a scalar field given as a sparse set of lattice blocks, so that a scene of
// millions of vertices never needs a dense grid (scene generation, TSDF reconstruction).
//
// Lattice: point (i, j, k) sits at origin + voxel_size · (i, j, k), 0 ≤ i < dims.x (etc.). A cell
// is the cube between lattice points (i..i+1, j..j+1, k..k+1). A block covers block_size³ cells;
// block (bx, by, bz) owns the cells whose lowest corner is block_size · (bx, by, bz) + [0, B)³.
//
// Field convention: a sample is *inside* when value < iso_value and *outside* otherwise; NaN
// means *unknown* (unobserved voxel): every cell with an unknown corner produces no triangle.
// Triangles are counter-clockwise seen from outside, i.e. their normals point towards increasing
// field values (for a signed distance field: away from the solid).
//
// Output: one vertex per crossed lattice edge that some emitted triangle uses, shared by all the
// cells around that edge (also across blocks), so the mesh is a connected 2-manifold wherever the
// surface is observed. The case table is derived at startup from face rules (see the .cpp), not
// copied: on a face with two diagonally opposite inside corners the inside corners are cut off
// separately, which neighbouring cells agree on because it depends on the face's signs only.
//
// The result does not depend on the thread count: vertices come block by block in block order,
// within a block in lattice-edge order; faces block by block in cell order.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace sm::algo {

struct MarchingCubesOptions {
  double voxel_size = 0.0;                           // lattice spacing h > 0
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // position of lattice point (0, 0, 0)
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();    // lattice points per axis, each ≥ 2
  int block_size = 8;                                // cells per block edge, 1..32
  float iso_value = 0.0f;
  bool vertex_blocks = false;  // also return, per vertex, the index of a block whose cells use it

  // Empty when the options are usable, otherwise what is wrong.
  std::string validate() const;
};

// Fills the (B+1)³ samples of block `block` (B = block_size): lattice points
// B·block + (x, y, z) for x, y, z in [0, B], x fastest: samples[(z·(B+1) + y)·(B+1) + x].
// Points outside the lattice may hold anything. Called concurrently for different blocks; must
// return the same value for the same lattice point whichever block asks (only the signs and the
// values at the two ends of crossed edges matter). block_index indexes MarchingCubesResult::blocks.
using MarchingCubesSampler =
    std::function<void(std::size_t block_index, const Eigen::Vector3i& block, std::span<float> samples)>;

struct MarchingCubesResult {
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> positions;       // #V by 3
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> faces;   // #F by 3
  std::vector<Eigen::Vector3i> blocks;      // the input blocks sorted (marching_cubes_block_less), unique
  std::vector<std::uint32_t> vertex_block;  // #V (if options.vertex_blocks): a block whose closed box holds the vertex
};

// The block order: z, then y, then x. A caller that passes blocks already in this order (and
// without duplicates) can use its own indices as block_index.
bool marching_cubes_block_less(const Eigen::Vector3i& a, const Eigen::Vector3i& b);

// Throws std::invalid_argument when options.validate() fails or a block lies outside the lattice
// (a caller's bug: validate options first). Blocks with no sign change simply produce nothing.
MarchingCubesResult marching_cubes(const MarchingCubesOptions& options, std::span<const Eigen::Vector3i> blocks,
                                   const MarchingCubesSampler& sample);

// ---- the derived case table, exposed for its tests ----
//
// Corner c in 0..7 sits at (c & 1, c >> 1 & 1, c >> 2 & 1). Edge e in 0..11 runs along axis
// a = e / 4; its lower corner has coordinate 0 along a and the bits (e & 1, e >> 1 & 1) along the
// other two axes in increasing axis order. Case index bit c is set when corner c is inside.
struct MarchingCubesCase {
  std::uint16_t edge_mask = 0;     // bit e: edge e is crossed
  std::uint8_t triangle_count = 0;
  std::array<std::uint8_t, 36> triangles{};  // triangle_count triples of edge ids, outward CCW
};

const std::array<MarchingCubesCase, 256>& marching_cubes_cases();
std::array<int, 2> marching_cubes_edge_corners(int edge);  // {lower corner, upper corner}

}  // namespace sm::algo
