#pragma once
// Internal to the scene generator: the room builder — what is placed so far and the placement
// helpers — shared by scene_layout.cpp (room, door, windows, entry point) and scene_furnish.cpp
// (the furniture groups).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/scene_models.hpp"

namespace sm::algo::scene::layout {

using V = Eigen::Vector3f;
using Eigen::Vector2d;
constexpr double kPi = 3.14159265358979323846;

// ---- footprints ----

struct Footprint {
  Vector2d c = Vector2d::Zero(), half = Vector2d::Zero();
  double yaw = 0;
};

// Whether two footprints come within `gap` of each other (separating axes).
bool overlap(const Footprint& a, const Footprint& b, double gap);

inline Eigen::Isometry3d pose_of(double yaw, const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = t;
  return p;
}

struct Opening {
  int wall = 0;
  double s0 = 0, s1 = 0, z0 = 0, z1 = 0;
};

struct WallItem {  // something standing against a wall, or hanging on it
  int wall;
  double s0, s1, z0, z1;
};

class Builder {
 public:
  Builder(Layout& layout, Rng& rng, Rng& breaks, double broken) : L(layout), rng(rng), breaks(breaks), broken(broken) {}

  Layout& L;
  Rng& rng;
  Rng& breaks;
  double broken;
  Rng* pushes = nullptr;  // set: furniture is pushed together (SceneOptions::pushed_together)
  double W = 0, D = 0, H = 0;
  std::vector<Opening> openings;
  std::vector<Footprint> occupied;
  std::vector<WallItem> wall_items;
  int book_rows = 0;

  int material(const Material& m) {
    L.materials.push_back(m);
    return static_cast<int>(L.materials.size()) - 1;
  }

  int new_instance(const std::string& category, const std::string& model, const Eigen::Isometry3d& pose) {
    L.instances.push_back({category, model, pose, Eigen::AlignedBox3d()});
    return static_cast<int>(L.instances.size()) - 1;
  }

  // Adds the model's solids to the scene as a new instance (or to `into`); thin parts may break
  // (truncated or gone).
  int place(const Model& m, const Eigen::Isometry3d& pose, const std::vector<int>& slots, int into = -1) {
    const int id = into >= 0 ? into : new_instance(m.category, m.name, pose);
    const Eigen::Matrix3f R = pose.linear().cast<float>();
    const V t = pose.translation().cast<float>();
    for (const ModelSolid& s : m.solids) {
      Primitive body = s.body;
      if (s.thin && broken > 0 && breaks.chance(broken)) {
        if (breaks.chance(0.5) || !truncate(body, static_cast<float>(breaks.uniform(0.25, 0.7)))) continue;
      }
      std::vector<Primitive> holes = s.holes;
      transform(body, R, t, id, slots);
      for (Primitive& p : holes) transform(p, R, t, id, slots);
      L.sdf.add_solid(body, holes);
      const Eigen::AlignedBox3f b = L.sdf.solids.back().bounds;
      L.instances[id].bounds.extend(b.cast<double>());
      const Eigen::Vector3f e = b.sizes();
      L.surface_area += 1.2 * (e.x() * e.y() + e.y() * e.z() + e.x() * e.z());
    }
    return id;
  }

  static void transform(Primitive& p, const Eigen::Matrix3f& R, const V& t, int id, const std::vector<int>& slots) {
    p.center = R * p.center + t;
    p.rotation = R * p.rotation;
    p.instance = id;
    p.material = slots[static_cast<std::size_t>(p.material)];
  }

  // Keeps the upper `keep` fraction of a part along its local z axis.
  static bool truncate(Primitive& p, float keep) {
    int k = -1;
    if (p.shape == Shape::box) k = 2;
    else if (p.shape == Shape::cylinder || p.shape == Shape::capsule) k = 1;
    if (k < 0) return false;
    const V axis = p.rotation.col(2);
    const float up = axis.z() >= 0 ? 1.0f : -1.0f;
    const float half = p.params[k], new_half = half * keep;
    p.center += up * (half - new_half) * axis;
    p.params[k] = new_half;
    if (p.shape == Shape::box) p.params[3] = std::min(p.params[3], new_half);
    if (p.shape == Shape::cylinder) p.params[2] = std::min(p.params[2], new_half);
    return true;
  }

  Footprint footprint(const Model& m, const Eigen::Isometry3d& pose) const {
    const Eigen::AlignedBox3f b = m.bounds();
    const double yaw = std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
    const Eigen::Vector3d c = pose * b.center().cast<double>();
    return {c.head<2>(), 0.5 * b.sizes().head<2>().cast<double>(), yaw};
  }

  bool inside_room(const Footprint& f) const {
    const Vector2d e(f.half.x() * std::abs(std::cos(f.yaw)) + f.half.y() * std::abs(std::sin(f.yaw)),
                     f.half.x() * std::abs(std::sin(f.yaw)) + f.half.y() * std::abs(std::cos(f.yaw)));
    return f.c.x() - e.x() >= 0.005 && f.c.x() + e.x() <= W - 0.005 && f.c.y() - e.y() >= 0.005 &&
           f.c.y() + e.y() <= D - 0.005;
  }

  // Inside the room and clear of everything placed, except occupied[ignore] (what it tucks under).
  bool free(const std::vector<Footprint>& fs, double gap = 0.06, std::size_t ignore = static_cast<std::size_t>(-1)) const {
    for (const Footprint& f : fs) {
      if (!inside_room(f)) return false;
      for (std::size_t i = 0; i < occupied.size(); ++i)
        if (i != ignore && overlap(f, occupied[i], gap)) return false;
    }
    return true;
  }

  // ---- walls: k = 0 (y = 0), 1 (x = W), 2 (y = D), 3 (x = 0); s runs along x or y ----
  double wall_length(int k) const { return (k % 2 == 0) ? W : D; }
  Vector2d wall_point(int k, double s) const {
    switch (k) {
      case 0: return {s, 0};
      case 1: return {W, s};
      case 2: return {s, D};
      default: return {0, s};
    }
  }
  static Vector2d inward(int k) {
    static const Vector2d n[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
    return n[k];
  }
  static double wall_yaw(int k) {
    static const double y[4] = {0, kPi / 2, kPi, -kPi / 2};
    return y[k];
  }

  // Pose of a model standing with its back `gap` from wall k, its origin at s along the wall.
  Eigen::Isometry3d against_wall(const Model& m, int k, double s, double gap, double z = 0.0) const {
    const double back = -m.bounds().min().y();
    const Vector2d p = wall_point(k, s) + inward(k) * (gap + back);
    return pose_of(wall_yaw(k), Eigen::Vector3d(p.x(), p.y(), z));
  }

  bool wall_span_free(int k, double s0, double s1, double z0, double z1) const {
    for (const Opening& o : openings)
      if (o.wall == k && s1 > o.s0 - 0.08 && s0 < o.s1 + 0.08 && z1 > o.z0 - 0.03 && z0 < o.z1) return false;
    for (const WallItem& w : wall_items)
      if (w.wall == k && s1 > w.s0 && s0 < w.s1 && z1 > w.z0 && z0 < w.z1) return false;
    return true;
  }

  // Tries to stand a model against a random wall; returns its pose.
  std::optional<Eigen::Isometry3d> place_against_wall(const Model& m, int tries = 40, int wall = -1) {
    const Eigen::AlignedBox3f b = m.bounds();
    const double hw = std::max(-b.min().x(), b.max().x());
    for (int i = 0; i < tries; ++i) {
      const int k = wall >= 0 ? wall : rng.index(4);
      const double len = wall_length(k);
      if (len < 2 * hw + 0.1) continue;
      const double s = rng.uniform(hw + 0.02, len - hw - 0.02);
      if (!wall_span_free(k, s - hw, s + hw, 0.0, b.max().z())) continue;
      const Eigen::Isometry3d pose = against_wall(m, k, s, rng.uniform(0.01, 0.04));
      if (!free({footprint(m, pose)})) continue;
      occupied.push_back(footprint(m, pose));
      wall_items.push_back({k, s - hw, s + hw, 0.0, b.max().z()});
      return pose;
    }
    return std::nullopt;
  }

  std::optional<Eigen::Isometry3d> hang_on_wall(const Model& m, double z_centre, int tries = 30) {
    const Eigen::AlignedBox3f b = m.bounds();
    const double hw = b.max().x();
    for (int i = 0; i < tries; ++i) {
      const int k = rng.index(4);
      const double len = wall_length(k);
      if (len < 2 * hw + 0.3) continue;
      const double s = rng.uniform(hw + 0.15, len - hw - 0.15);
      const double z0 = z_centre + b.min().z(), z1 = z_centre + b.max().z();
      if (z1 > H - 0.1 || !wall_span_free(k, s - hw, s + hw, z0, z1)) continue;
      const Vector2d p = wall_point(k, s);
      wall_items.push_back({k, s - hw, s + hw, z0, z1});
      return pose_of(wall_yaw(k), Eigen::Vector3d(p.x(), p.y(), z_centre));
    }
    return std::nullopt;
  }

  void build_room(double t, bool ceiling, bool back_faces);
  void furnish();

 private:
  void table_group();
  double pushed_in_distance(const Model& table, const Model& chair);
  void push_in(Eigen::Isometry3d& chair_pose, const Eigen::Isometry3d& table_pose, double x, double side, double distance);
  void desk_group();
  void sofa_group();
  void shelves();
  void cabinets();
  void small_things();
  void clutter_on(const Eigen::Isometry3d& surface, double top, const Eigen::AlignedBox2d& area, int count);
  void fill_compartment(const Eigen::Isometry3d& shelf, const Eigen::AlignedBox3f& c);
};

}  // namespace sm::algo::scene::layout
