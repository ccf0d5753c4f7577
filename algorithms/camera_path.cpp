#include "algorithms/camera_path.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

namespace sm::algo {

namespace {
Eigen::Matrix4d pose_looking(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 0) = x;
  m.block<3, 1>(0, 1) = y;
  m.block<3, 1>(0, 2) = z;
  m.block<3, 1>(0, 3) = eye;
  return m;
}
}  // namespace

std::string CameraPathOptions::validate() const {
  if (!(room_max.array() > room_min.array()).all()) return "room bounds are empty";
  if (frames == 0 || frames > 1000000) return "frames must be 1 … 1,000,000";
  if (!(eye_height > 0 && eye_height < room_max.z() - room_min.z())) return "eye height must lie between floor and ceiling";
  const Eigen::Vector3d size = room_max - room_min;
  if (!(wall_margin >= 0 && 2 * wall_margin < std::min(size.x(), size.y()))) return "wall margin leaves no room to walk";
  return {};
}

std::vector<Eigen::Matrix4d> camera_path(const CameraPathOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> wobble(0.0, 1.0);
  const Eigen::Vector3d centre = 0.5 * (o.room_min + o.room_max);
  const double rx = 0.5 * (o.room_max.x() - o.room_min.x()) - o.wall_margin;
  const double ry = 0.5 * (o.room_max.y() - o.room_min.y()) - o.wall_margin;
  const double phase = std::uniform_real_distribution<double>(0, 2 * std::numbers::pi)(rng);
  std::vector<Eigen::Matrix4d> poses;
  poses.reserve(o.frames);
  for (std::size_t i = 0; i < o.frames; ++i) {
    // Walk the loop once; look across the room, towards a point swinging around the centre,
    // so that every wall and the furniture are seen from two sides.
    const double t = phase + 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(o.frames);
    const Eigen::Vector3d eye(centre.x() + rx * std::cos(t) + 0.05 * wobble(rng),
                              centre.y() + ry * std::sin(t) + 0.05 * wobble(rng),
                              o.room_min.z() + o.eye_height + 0.03 * wobble(rng));
    const double look = t + std::numbers::pi + 0.6 * std::sin(3 * t);
    const Eigen::Vector3d target(centre.x() + 0.6 * rx * std::cos(look), centre.y() + 0.6 * ry * std::sin(look),
                                 o.room_min.z() + 0.6 + 0.2 * std::sin(2 * t));
    poses.push_back(pose_looking(eye, target));
  }
  return poses;
}

std::vector<Eigen::Matrix4d> drifted(const std::vector<Eigen::Matrix4d>& poses, double rotation_step_degrees,
                                     double translation_step, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 1.0);
  Eigen::Vector3d angle = Eigen::Vector3d::Zero(), offset = Eigen::Vector3d::Zero();
  std::vector<Eigen::Matrix4d> out;
  out.reserve(poses.size());
  const double rad = rotation_step_degrees * std::numbers::pi / 180.0;
  for (const auto& pose : poses) {
    angle += rad * Eigen::Vector3d(step(rng), step(rng), step(rng));
    offset += translation_step * Eigen::Vector3d(step(rng), step(rng), step(rng));
    Eigen::Matrix4d error = Eigen::Matrix4d::Identity();
    if (angle.norm() > 0) error.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angle.norm(), angle.normalized()).toRotationMatrix();
    error.topRightCorner<3, 1>() = offset;
    out.push_back(pose * error);
  }
  return out;
}

}  // namespace sm::algo
