#pragma once
// The 3D view's camera: orbits a target point in a z-up world (the generator's and the
// renderer's convention, ops/render.cpp), with perspective projection in OpenGL clip space.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sm::app {

class OrbitCamera {
 public:
  static constexpr float kFovYDegrees = 50.0f;

  void set_viewport(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  // Shows the whole box from the current direction.
  void fit(const Eigen::AlignedBox3f& box);
  // Looks at `box` (a region, say) from the current direction, close enough to fill the view.
  void frame(const Eigen::AlignedBox3f& box) { fit(box); }
  enum class Preset { iso, top, front, side };
  void set_preset(Preset preset);

  // Screen deltas in pixels.
  void orbit(float dx, float dy);
  void pan(float dx, float dy);
  void zoom(float steps);  // positive: closer
  // APP-37: zooms keeping the point under pixel (x, y) where it is on screen (on the plane
  // through the target facing the camera), as every 3D tool an annotator knows does.
  void zoom_at(float steps, float x, float y);

  Eigen::Vector3f eye() const;
  Eigen::Matrix4f view() const;        // world → OpenGL eye space (looking down −z)
  Eigen::Matrix4f projection() const;  // eye → clip
  Eigen::Matrix4f view_projection() const { return projection() * view(); }
  Eigen::Vector3f forward() const { return (target_ - eye()).normalized(); }

 private:
  Eigen::Vector3f target_ = Eigen::Vector3f::Zero();
  float distance_ = 5.0f;
  float yaw_ = -2.2f, pitch_ = 0.6f;  // radians; yaw around z from +x, pitch above the xy plane
  float scene_radius_ = 1.0f;
  int width_ = 1, height_ = 1;
};

}  // namespace sm::app
