#pragma once
// Uniform samples of a mesh's surface (paper §7.1: the scene is sampled by 20,000 points before
// object search, so an object has 100–200 of them whatever the mesh's resolution). Stratified
// over the faces' cumulative area — one sample per equal slice of area, at a random place in
// it — so coverage is even without the clumps of independent draws. spec/search.md SRC-1, SRC-2.

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/rasterize.hpp"  // PositionsView, FacesView

namespace sm::algo {

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  // unit
  std::vector<std::uint32_t> vertex;     // the nearest corner of the face sampled: what the point belongs to
};

// `vertex_normals` (#V, or empty: face normals) are interpolated at each sample. Fewer samples
// than asked only when the surface has no area. Deterministic for a seed.
SurfaceSamples sample_surface(const PositionsView& positions, const FacesView& faces,
                              std::span<const Eigen::Vector3f> vertex_normals, std::size_t count, std::uint64_t seed);

}  // namespace sm::algo
