#pragma once
// An n × n grid over [0, 1]² with z = height(x, y), two triangles per cell, counter-clockwise
// seen from +z: the small meshes of the algorithm tests.

#include <Eigen/Core>

#include <cstdint>

namespace sm::testing {

using GridPositions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using GridFaces = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

template <typename Height>
void height_grid(GridPositions& p, GridFaces& f, int n, Height height) {
  p.resize(n * n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float fx = static_cast<float>(x) / (n - 1), fy = static_cast<float>(y) / (n - 1);
      p.row(y * n + x) << fx, fy, height(fx, fy);
    }
  f.resize(2 * (n - 1) * (n - 1), 3);
  Eigen::Index k = 0;
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const auto v = static_cast<std::uint32_t>(y * n + x), un = static_cast<std::uint32_t>(n);
      f.row(k++) << v, v + 1, v + un;
      f.row(k++) << v + 1, v + un + 1, v + un;
    }
}

}  // namespace sm::testing
