#include "app/orbit_camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sm::app {

namespace {
constexpr float kPitchLimit = 1.5690f;  // just short of straight down, so "up" stays defined
}

void OrbitCamera::set_viewport(int width, int height) {
  width_ = std::max(width, 1);
  height_ = std::max(height, 1);
}

void OrbitCamera::fit(const Eigen::AlignedBox3f& box) {
  if (box.isEmpty()) return;
  target_ = box.center();
  scene_radius_ = std::max(0.5f * box.diagonal().norm(), 1e-3f);
  const float half_fov_y = 0.5f * kFovYDegrees * std::numbers::pi_v<float> / 180.0f;
  const float aspect = static_cast<float>(width_) / static_cast<float>(height_);
  const float half_fov = std::min(half_fov_y, std::atan(std::tan(half_fov_y) * aspect));
  distance_ = 1.05f * scene_radius_ / std::sin(half_fov);
}

void OrbitCamera::set_preset(Preset preset) {
  switch (preset) {
    case Preset::iso: yaw_ = -2.2f, pitch_ = 0.6f; break;
    case Preset::top: yaw_ = -std::numbers::pi_v<float> / 2, pitch_ = kPitchLimit; break;
    case Preset::front: yaw_ = -std::numbers::pi_v<float> / 2, pitch_ = 0.0f; break;  // from −y looking along +y
    case Preset::side: yaw_ = 0.0f, pitch_ = 0.0f; break;                             // from +x looking along −x
  }
}

void OrbitCamera::orbit(float dx, float dy) {
  yaw_ -= dx * 0.008f;
  pitch_ = std::clamp(pitch_ + dy * 0.008f, -kPitchLimit, kPitchLimit);
}

void OrbitCamera::pan(float dx, float dy) {
  // One pixel moves the target by one pixel's worth of the plane through it.
  const float half_fov_y = 0.5f * kFovYDegrees * std::numbers::pi_v<float> / 180.0f;
  const float per_pixel = 2.0f * distance_ * std::tan(half_fov_y) / static_cast<float>(height_);
  const Eigen::Vector3f f = forward();
  Eigen::Vector3f right = f.cross(Eigen::Vector3f::UnitZ());
  if (right.norm() < 1e-6f) right = Eigen::Vector3f::UnitX();
  right.normalize();
  const Eigen::Vector3f up = right.cross(f).normalized();
  target_ += (-dx * right + dy * up) * per_pixel;
}

void OrbitCamera::zoom(float steps) {
  distance_ = std::clamp(distance_ * std::pow(0.85f, steps), 1e-3f * scene_radius_, 100.0f * scene_radius_);
}

void OrbitCamera::zoom_at(float steps, float x, float y) {
  const float half_fov_y = 0.5f * kFovYDegrees * std::numbers::pi_v<float> / 180.0f;
  const float per_pixel = 2.0f * distance_ * std::tan(half_fov_y) / static_cast<float>(height_);
  const Eigen::Vector3f f = forward();
  Eigen::Vector3f right = f.cross(Eigen::Vector3f::UnitZ());
  if (right.norm() < 1e-6f) right = Eigen::Vector3f::UnitX();
  right.normalize();
  const Eigen::Vector3f up = right.cross(f).normalized();
  const Eigen::Vector3f offset = ((x - 0.5f * static_cast<float>(width_)) * right -
                                  (y - 0.5f * static_cast<float>(height_)) * up) * per_pixel;
  const float before = distance_;
  zoom(steps);
  // The cursor's point was target + offset; at the new distance a pixel spans k times as much,
  // so moving the target by (1 − k) · offset leaves that point under the cursor.
  target_ += (1.0f - distance_ / before) * offset;
}

Eigen::Vector3f OrbitCamera::eye() const {
  const Eigen::Vector3f dir(std::cos(pitch_) * std::cos(yaw_), std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_));
  return target_ + distance_ * dir;
}

Eigen::Matrix4f OrbitCamera::view() const {
  const Eigen::Vector3f e = eye();
  const Eigen::Vector3f f = (target_ - e).normalized();
  Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitZ());
  if (s.norm() < 1e-6f) s = Eigen::Vector3f::UnitX();
  s.normalize();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4f OrbitCamera::projection() const {
  // Near and far follow the distance, so depth precision stays where the scene is.
  const float n = std::max(distance_ - 2.0f * scene_radius_, distance_ * 0.01f);
  const float f = distance_ + 2.0f * scene_radius_;
  const float t = 1.0f / std::tan(0.5f * kFovYDegrees * std::numbers::pi_v<float> / 180.0f);
  const float aspect = static_cast<float>(width_) / static_cast<float>(height_);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2.0f * f * n / (n - f);
  p(3, 2) = -1.0f;
  return p;
}

}  // namespace sm::app
