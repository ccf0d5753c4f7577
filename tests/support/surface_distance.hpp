#pragma once
// Point-to-triangle-mesh distance for tests of reconstructed geometry: triangles binned in a
// uniform grid, a query searches the cells within `reach` of the point, so it answers exactly for
// distances up to `reach` (further points report "beyond reach").

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <unordered_map>
#include <vector>

namespace sm::testing {

// Ericson, Real-Time Collision Detection §5.1.5: the point of triangle abc closest to p, and its
// barycentric coordinates.
inline Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           const Eigen::Vector3d& c, Eigen::Vector3d& bary) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return bary = {1, 0, 0}, a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bary = {0, 1, 0}, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return bary = {1 - v, v, 0}, a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return bary = {0, 0, 1}, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return bary = {1 - w, 0, w}, a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return bary = {0, 1 - w, w}, b + w * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  bary = {1 - v - w, v, w};
  return a + ab * v + ac * w;
}

class SurfaceDistance {
 public:
  struct Hit {
    double distance = std::numeric_limits<double>::infinity();  // infinity: beyond reach
    std::uint32_t face = 0;
    Eigen::Vector3d bary = Eigen::Vector3d::Zero();
  };

  SurfaceDistance(std::span<const Eigen::Vector3f> positions, std::span<const std::array<std::uint32_t, 3>> faces, double reach)
      : positions_(positions), faces_(faces), cell_(reach) {
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
      for (auto v : faces[f]) {
        lo = lo.cwiseMin(positions[v].cast<double>());
        hi = hi.cwiseMax(positions[v].cast<double>());
      }
      const auto a = cell_of(lo), b = cell_of(hi);
      for (int z = a[2]; z <= b[2]; ++z)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int x = a[0]; x <= b[0]; ++x) grid_[key({x, y, z})].push_back(f);
    }
  }

  Hit nearest(const Eigen::Vector3d& p) const {
    Hit best;
    const auto c = cell_of(p);
    for (int z = c[2] - 1; z <= c[2] + 1; ++z)
      for (int y = c[1] - 1; y <= c[1] + 1; ++y)
        for (int x = c[0] - 1; x <= c[0] + 1; ++x) {
          auto it = grid_.find(key({x, y, z}));
          if (it == grid_.end()) continue;
          for (auto f : it->second) {
            Eigen::Vector3d bary;
            const auto& t = faces_[f];
            const Eigen::Vector3d q = closest_on_triangle(p, positions_[t[0]].cast<double>(), positions_[t[1]].cast<double>(),
                                                          positions_[t[2]].cast<double>(), bary);
            const double d = (q - p).norm();
            if (d < best.distance) best = {d, f, bary};
          }
        }
    if (best.distance > cell_) best.distance = std::numeric_limits<double>::infinity();
    return best;
  }

 private:
  std::array<int, 3> cell_of(const Eigen::Vector3d& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_)),
            static_cast<int>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t key(std::array<int, 3> c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c[0]) & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c[1]) & 0x1FFFFF) << 21) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c[2]) & 0x1FFFFF));
  }

  std::span<const Eigen::Vector3f> positions_;
  std::span<const std::array<std::uint32_t, 3>> faces_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
};

}  // namespace sm::testing
