#pragma once
// Internal to the scene generator: signed-distance primitives, solids (a body minus holes), and
// their evaluation restricted to the solids that can matter in a region of space.
//
// Every distance here is 1-Lipschitz and zero on the surface, negative inside (exact Euclidean
// distance except for ellipsoids, which use a bound). min (union) and max(body, −hole) (CSG
// difference) keep that property, which is what makes the narrow-band culling below exact:
// |f(centre)| > r means no surface within r of the centre.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <span>
#include <vector>

namespace sm::algo::scene {

enum class Shape : std::uint8_t {
  box,        // params: half extents x, y, z; edge rounding radius
  cylinder,   // axis = local z; params: radius, half height, edge rounding
  cone,       // capped cone along local z; params: bottom radius, top radius, half height
  ellipsoid,  // params: radii x, y, z (distance bound (|q/r| − 1)·min r)
  capsule,    // segment along local z; params: radius, half length
  torus,      // in the local xy plane; params: major radius, minor radius
};

struct Primitive {
  Shape shape = Shape::box;
  Eigen::Vector4f params = Eigen::Vector4f::Zero();
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  // local → parent frame
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  std::int32_t instance = -1;
  std::int32_t material = 0;
  // For a hole: the thickness of the wall it leaves. Below the voxel size it would mesh as
  // fragments, so it is not cut at coarser resolutions (SceneSdf::resolution). 0: always cut.
  float detail = 0.0f;
};

float primitive_distance(const Primitive& p, const Eigen::Vector3f& x);
Eigen::AlignedBox3f primitive_bounds(const Primitive& p);
// Outward unit normal of the primitive's level set at x (central differences).
Eigen::Vector3f primitive_normal(const Primitive& p, const Eigen::Vector3f& x);

// prims[first] is the body; prims[first + 1, first + count) are holes cut out of it.
struct Solid {
  std::uint32_t first = 0, count = 1;
  Eigen::AlignedBox3f bounds;  // of the body
};

struct SceneSdf {
  std::vector<Primitive> prims;
  std::vector<Solid> solids;
  float resolution = 0.0f;  // the voxel size being meshed

  void add_solid(const Primitive& body, std::span<const Primitive> holes = {});

  float solid_distance(std::uint32_t s, const Eigen::Vector3f& x) const;
  // Also reports which primitive attains the value (the body or a hole).
  float solid_distance(std::uint32_t s, const Eigen::Vector3f& x, std::uint32_t& attaining) const;
  float distance(std::span<const std::uint32_t> solids_to_use, const Eigen::Vector3f& x) const;
  // The primitive that attains the minimum (its instance owns the point); returns the distance.
  float nearest(std::span<const std::uint32_t> solids_to_use, const Eigen::Vector3f& x, std::uint32_t& prim) const;
};

// The lattice the scene is meshed on (see marching_cubes.hpp) and the box outside which the
// field is unknown (NaN): nothing is meshed there.
struct Lattice {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  double h = 0.0;
  int block_size = 8;  // even
  Eigen::AlignedBox3f observed;
};

// Blocks within the narrow band of the surface, in marching_cubes_block_less order, each with
// the solids that can be nearest somewhere in its closed box: candidates[offsets[i], offsets[i+1]).
struct BandBlocks {
  std::vector<Eigen::Vector3i> blocks;
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> candidates;
  std::span<const std::uint32_t> of(std::size_t i) const {
    return {candidates.data() + offsets[i], candidates.data() + offsets[i + 1]};
  }
};

BandBlocks narrow_band_blocks(const SceneSdf& sdf, const Lattice& lattice);

// Fills the (B+1)³ samples of a block for marching cubes. Samples far from the surface get a
// value of the right sign only; the ends of every crossed edge get the exact distance.
void sample_block(const SceneSdf& sdf, const Lattice& lattice, std::span<const std::uint32_t> candidates,
                  const Eigen::Vector3i& block, std::span<float> samples);

// Lattice edges with a sign change owned by the block (lowest point in the block), i.e. the
// vertices marching cubes would create there: for estimating the vertex count at a voxel size.
std::size_t count_crossed_edges(const SceneSdf& sdf, const Lattice& lattice, std::span<const std::uint32_t> candidates,
                                const Eigen::Vector3i& block);

}  // namespace sm::algo::scene
