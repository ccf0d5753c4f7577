#pragma once
// The mesh vertex nearest to each of a few query points (a 3D stroke): one parallel pass over
// the vertices that keeps every query's best, so P queries cost one read of the positions
// rather than P — no index to build for a stroke of tens of points.

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/rasterize.hpp"  // PositionsView

namespace sm::algo {

// Index of the nearest vertex per query (ties: the smaller index); empty when there are no
// vertices.
std::vector<std::uint32_t> nearest_vertices(const PositionsView& positions, std::span<const Eigen::Vector3f> queries);

}  // namespace sm::algo
