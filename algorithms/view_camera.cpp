#include "algorithms/view_camera.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sm::algo {

Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up, int width,
               int height, double fov_degrees) {
  Camera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * fov_degrees * std::numbers::pi / 180.0);
  c.cx = 0.5 * width - 0.5;
  c.cy = 0.5 * height - 0.5;
  const Eigen::Vector3d z = (target - eye).normalized();  // forward
  Eigen::Vector3d x = z.cross(up);                        // right
  if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitY());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // down
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  c.world_to_camera.setIdentity();
  c.world_to_camera.topLeftCorner<3, 3>() = r;
  c.world_to_camera.topRightCorner<3, 1>() = -r * eye;
  return c;
}

Camera framing_camera(const Eigen::Vector3d& min, const Eigen::Vector3d& max, ViewKind kind, int width, int height) {
  const Eigen::Vector3d centre = 0.5 * (min + max);
  const Eigen::Vector3d extent = (max - min).cwiseMax(1e-3);
  const double fov = 50;
  const double aspect = static_cast<double>(width) / height;
  const double tan_half = std::tan(0.5 * fov * std::numbers::pi / 180.0);
  if (kind == ViewKind::top) {
    // Far enough above the top that the footprint fits both image directions.
    const double fit = std::max(extent.x() / (2 * tan_half), extent.y() * aspect / (2 * tan_half));
    const Eigen::Vector3d eye(centre.x(), centre.y(), max.z() + 1.05 * fit);
    return look_at(eye, centre, Eigen::Vector3d::UnitY(), width, height, fov);
  }
  const double radius = 0.5 * extent.norm();
  const Eigen::Vector3d direction = Eigen::Vector3d(-1.0, -1.3, 1.1).normalized();
  const Eigen::Vector3d eye = centre + direction * (radius / tan_half * 1.05);
  return look_at(eye, centre, Eigen::Vector3d::UnitZ(), width, height, fov);
}

}  // namespace sm::algo
