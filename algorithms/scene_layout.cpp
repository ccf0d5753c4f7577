// The room and its furnishing: walls with a door and windows cut out, then groups of furniture
// placed without collisions (a table with identical chairs around it, desks with office chairs and
// clutter, a sofa corner, bookshelves with books, cabinets, plants, boxes, wall pictures).
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>

#include "algorithms/scene_models.hpp"

namespace sm::algo::scene {

namespace {

using V = Eigen::Vector3f;
using Eigen::Vector2d;
constexpr double kPi = 3.14159265358979323846;

// ---- materials ----

Eigen::Vector3f rgb(int r, int g, int b) { return Eigen::Vector3f(r, g, b) / 255.0f; }

template <std::size_t N>
Eigen::Vector3f pick(Rng& rng, const std::array<Eigen::Vector3f, N>& colours) {
  const Eigen::Vector3f c = colours[static_cast<std::size_t>(rng.index(static_cast<int>(N)))];
  return (c * static_cast<float>(rng.uniform(0.93, 1.05))).cwiseMin(1.0f);
}

Material wood(Rng& rng) {
  return {pick<5>(rng, {rgb(184, 140, 92), rgb(140, 97, 58), rgb(103, 70, 44), rgb(204, 174, 128), rgb(120, 82, 55)}),
          Pattern::wood, 0.10f, 0.004f};
}
Material fabric(Rng& rng) {
  return {pick<7>(rng, {rgb(92, 98, 108), rgb(140, 132, 120), rgb(62, 76, 112), rgb(112, 52, 48), rgb(76, 98, 78),
                        rgb(52, 52, 56), rgb(160, 150, 130)}),
          Pattern::fabric, 0.06f, 0.01f};
}
Material metal(Rng& rng) {
  return {pick<3>(rng, {rgb(150, 152, 156), rgb(40, 40, 42), rgb(190, 190, 186)}), Pattern::plain, 0.03f, 0.02f};
}
Material plastic(Rng& rng) {
  return {pick<4>(rng, {rgb(226, 226, 222), rgb(32, 32, 34), rgb(150, 150, 152), rgb(196, 84, 52)}), Pattern::plain,
          0.03f, 0.03f};
}
Material plain(const Eigen::Vector3f& c, float grain = 0.03f, float scale = 0.03f) {
  return {c, Pattern::plain, grain, scale};
}

// ---- footprints ----

struct Footprint {
  Vector2d c = Vector2d::Zero(), half = Vector2d::Zero();
  double yaw = 0;
};

bool overlap(const Footprint& a, const Footprint& b, double gap) {
  const Vector2d ax[4] = {{std::cos(a.yaw), std::sin(a.yaw)}, {-std::sin(a.yaw), std::cos(a.yaw)},
                          {std::cos(b.yaw), std::sin(b.yaw)}, {-std::sin(b.yaw), std::cos(b.yaw)}};
  const Vector2d d = b.c - a.c;
  for (const Vector2d& n : ax) {
    const double ra = a.half.x() * std::abs(n.dot(ax[0])) + a.half.y() * std::abs(n.dot(ax[1]));
    const double rb = b.half.x() * std::abs(n.dot(ax[2])) + b.half.y() * std::abs(n.dot(ax[3]));
    if (std::abs(n.dot(d)) > ra + rb + gap) return false;
  }
  return true;
}

Eigen::Isometry3d pose_of(double yaw, const Eigen::Vector3d& t) {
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

  bool free(const std::vector<Footprint>& fs, double gap = 0.06) const {
    for (const Footprint& f : fs) {
      if (!inside_room(f)) return false;
      for (const Footprint& o : occupied)
        if (overlap(f, o, gap)) return false;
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
  void desk_group();
  void sofa_group();
  void shelves();
  void cabinets();
  void small_things();
  void clutter_on(const Eigen::Isometry3d& surface, double top, const Eigen::AlignedBox2d& area, int count);
  void fill_compartment(const Eigen::Isometry3d& shelf, const Eigen::AlignedBox3f& c);
};

void Builder::build_room(double t, bool ceiling, bool back_faces) {
  const double top = ceiling ? H + t : (back_faces ? H : H + 0.1);
  // Door and windows.
  const int door_wall = rng.index(4);
  {
    const double w = rng.uniform(0.8, 0.95), h = rng.uniform(2.0, 2.1);
    const double s0 = rng.uniform(0.25, wall_length(door_wall) - 0.25 - w);
    openings.push_back({door_wall, s0, s0 + w, -t - 0.1, h});
  }
  const int windows = rng.chance(0.5) ? 2 : 1;
  for (int i = 0, tries = 0; i < windows && tries < 40; ++tries) {
    int k = rng.index(4);
    if (k == door_wall && tries < 20) continue;
    const double len = wall_length(k);
    const double w = rng.uniform(0.9, std::min(1.8, len - 1.2));
    const double s0 = rng.uniform(0.5, len - 0.5 - w);
    const double z0 = rng.uniform(0.8, 1.0), z1 = std::min(rng.uniform(1.95, 2.3), H - 0.2);
    bool clash = false;
    for (const Opening& o : openings) clash |= o.wall == k && s0 < o.s1 + 0.4 && s0 + w > o.s0 - 0.4;
    if (clash) continue;
    openings.push_back({k, s0, s0 + w, z0, z1});
    ++i;
  }

  // Floor, walls (each minus its openings) and ceiling.
  const int floor_mat = [&] {
    const double r = rng.uniform();
    if (r < 0.5) return material({wood(rng).albedo, Pattern::planks, 0.08f, 0.004f});
    if (r < 0.75) return material({pick<3>(rng, {rgb(196, 192, 184), rgb(170, 160, 150), rgb(210, 206, 200)}), Pattern::tiles, 0.04f, 0.02f});
    return material({pick<3>(rng, {rgb(90, 96, 104), rgb(120, 110, 96), rgb(70, 76, 90)}), Pattern::carpet, 0.07f, 0.004f});
  }();
  const Material paint{pick<4>(rng, {rgb(222, 220, 208), rgb(206, 210, 214), rgb(226, 216, 196), rgb(196, 206, 190)}),
                       Pattern::paint, 0.025f, 0.3f};
  const int wall_mat = material(paint);
  const int trim_mat = material(plain(rgb(236, 234, 228), 0.02f));
  const float T = static_cast<float>(t), Wf = static_cast<float>(W), Df = static_cast<float>(D), Hf = static_cast<float>(H);
  {
    const int id = new_instance("floor", "room/floor", Eigen::Isometry3d::Identity());
    Primitive slab = box(V(0.5f * Wf, 0.5f * Df, -0.5f * T), V(0.5f * Wf + T, 0.5f * Df + T, 0.5f * T), 0, floor_mat);
    slab.instance = id;
    L.sdf.add_solid(slab);
    L.instances[id].bounds = primitive_bounds(slab).cast<double>();
  }
  std::vector<int> opening_instance(openings.size());
  for (std::size_t i = 0; i < openings.size(); ++i) {
    const Opening& o = openings[i];
    const Vector2d p = wall_point(o.wall, 0.5 * (o.s0 + o.s1));
    opening_instance[i] = new_instance(i == 0 ? "door" : "window", i == 0 ? "room/door" : "room/window",
                                       pose_of(wall_yaw(o.wall), Eigen::Vector3d(p.x(), p.y(), std::max(o.z0, 0.0))));
  }
  const float ztop = static_cast<float>(top);
  for (int k = 0; k < 4; ++k) {
    const bool along_x = k % 2 == 0;
    const float len = along_x ? Wf : Df;
    const float across = (k == 0 || k == 3) ? -0.5f * T : (k == 1 ? Wf : Df) + 0.5f * T;
    const V c = along_x ? V(0.5f * len, across, 0.5f * (ztop - T)) : V(across, 0.5f * len, 0.5f * (ztop - T));
    const V half = along_x ? V(0.5f * len + T, 0.5f * T, 0.5f * (ztop + T)) : V(0.5f * T, 0.5f * len + T, 0.5f * (ztop + T));
    Primitive slab = box(c, half, 0, wall_mat);
    const int id = new_instance("wall", "room/wall", Eigen::Isometry3d::Identity());
    slab.instance = id;
    std::vector<Primitive> holes;
    for (std::size_t i = 0; i < openings.size(); ++i) {
      const Opening& o = openings[i];
      if (o.wall != k) continue;
      const float sc = static_cast<float>(0.5 * (o.s0 + o.s1)), sh = static_cast<float>(0.5 * (o.s1 - o.s0));
      const float zc = static_cast<float>(0.5 * (o.z0 + o.z1)), zh = static_cast<float>(0.5 * (o.z1 - o.z0));
      Primitive hole = box(along_x ? V(sc, across, zc) : V(across, sc, zc),
                           along_x ? V(sh, 0.5f * T + 0.2f, zh) : V(0.5f * T + 0.2f, sh, zh), 0, trim_mat);
      hole.instance = opening_instance[i];
      holes.push_back(hole);
    }
    L.sdf.add_solid(slab, holes);
    L.instances[id].bounds = primitive_bounds(slab).cast<double>();
  }
  if (ceiling) {
    const int id = new_instance("ceiling", "room/ceiling", Eigen::Isometry3d::Identity());
    Primitive slab = box(V(0.5f * Wf, 0.5f * Df, Hf + 0.5f * T), V(0.5f * Wf + T, 0.5f * Df + T, 0.5f * T), 0,
                         material(plain(rgb(234, 234, 230), 0.015f, 0.3f)));
    slab.instance = id;
    L.sdf.add_solid(slab);
    L.instances[id].bounds = primitive_bounds(slab).cast<double>();
  }
  L.surface_area += W * D * (ceiling ? 2 : 1) + 2 * (W + D) * H;

  // Door (frame: origin at the bottom centre of the opening on the wall's room side, x along the
  // wall, y into the room): casing around the opening, a leaf standing open on its hinges, a handle.
  {
    const Opening& o = openings[0];
    const int id = opening_instance[0];
    Model door;
    door.slots = 3;  // 0 leaf, 1 casing (trim), 2 handle
    const float hw = static_cast<float>(0.5 * (o.s1 - o.s0)), hf = static_cast<float>(o.z1);
    for (const float s : {-1.0f, 1.0f})
      door.solids.push_back({box(V(s * (hw + 0.035f), 0.005f, 0.5f * hf), V(0.035f, 0.012f, 0.5f * hf + 0.005f), 0.003f, 1), {}, false});
    door.solids.push_back({box(V(0, 0.005f, hf + 0.035f), V(hw + 0.07f, 0.012f, 0.035f), 0.003f, 1), {}, false});
    const float opened = static_cast<float>(rng.chance(0.15) ? rng.uniform(0.0, 0.1) : rng.uniform(0.4, 1.7));
    const float side = rng.chance(0.5) ? 1.0f : -1.0f;  // hinge at +x or −x of the opening
    const Eigen::Matrix3f turn = rot_z(-side * opened);
    const V hinge(side * (hw - 0.01f), 0.0f, 0.0f);
    const float lw = hw - 0.012f;  // half width of the leaf
    door.solids.push_back({box(hinge + turn * V(-side * lw, -0.02f, 0) + V(0, 0, 0.5f * hf + 0.002f),
                               V(lw, 0.02f, 0.5f * hf - 0.006f), 0.004f, 0, turn), {}, false});
    const V knob = hinge + turn * V(-side * (2 * lw - 0.07f), 0.012f, 0) + V(0, 0, 1.0f);
    door.solids.push_back({capsule(knob - turn * V(0.06f, 0, 0), knob + turn * V(0.06f, 0, 0), 0.01f, 2), {}, true});
    const std::vector<int> slots = {material(rng.chance(0.5) ? wood(rng) : plain(rgb(230, 228, 222), 0.02f)), trim_mat,
                                    material(metal(rng))};
    place(door, L.instances[id].pose, slots, id);
    // Keep the swing area clear.
    const double w = o.s1 - o.s0;
    const Vector2d c = wall_point(o.wall, 0.5 * (o.s0 + o.s1)) + inward(o.wall) * (0.5 * w + 0.1);
    occupied.push_back({c, Vector2d(0.5 * w + 0.15, 0.5 * w + 0.15), wall_yaw(o.wall)});
  }
  // Windows: a frame with one or two panes inside the wall (glass is not scanned) and a sill.
  const int frame_mat = material(plain(rgb(238, 238, 234), 0.02f));
  for (std::size_t i = 1; i < openings.size(); ++i) {
    const Opening& o = openings[i];
    const int id = opening_instance[i];
    const float hw = static_cast<float>(0.5 * (o.s1 - o.s0)), hh = static_cast<float>(0.5 * (o.z1 - o.z0));
    const float depth = -0.4f * T;
    Model window;
    window.slots = 1;
    std::vector<Primitive> panes;
    const int n = hw > 0.5f ? 2 : 1;
    const float pw = (2 * hw - 0.1f - (n - 1) * 0.05f) / n;
    for (int p = 0; p < n; ++p)
      panes.push_back(box(V(-hw + 0.05f + pw * (p + 0.5f) + p * 0.05f, depth, hh), V(0.5f * pw, 0.05f, hh - 0.05f), 0, 0));
    window.solids.push_back({box(V(0, depth, hh), V(hw + 0.01f, 0.03f, hh + 0.01f), 0, 0), panes, false});
    window.solids.push_back({box(V(0, 0.015f, -0.015f), V(hw + 0.06f, 0.035f, 0.018f), 0.004f, 0), {}, false});
    place(window, L.instances[id].pose, {frame_mat}, id);
  }
}

// ---- furniture groups ----

void Builder::table_group() {
  static const char* tables[] = {"rect-a", "rect-b", "round-a"};
  static const char* chairs[] = {"armless-a", "armless-b", "arms-a"};
  const Model table = make_table(tables[rng.index(3)]);
  const Model chair = make_chair(chairs[rng.index(rng.chance(0.8) ? 2 : 3)]);
  const Eigen::AlignedBox3f tb = table.bounds();
  const bool round = table.name == "table/round-a";
  const std::vector<int> table_slots = {material(wood(rng)), material(table.name == "table/rect-b" ? metal(rng) : wood(rng))};
  const std::vector<int> chair_slots = {material(chair.name == "chair/armless-b" ? metal(rng) : wood(rng)),
                                        material(chair.name == "chair/armless-b" ? plastic(rng) : fabric(rng))};
  for (int attempt = 0; attempt < 40; ++attempt) {
    const double yaw = (W >= D ? 0.0 : kPi / 2) + rng.uniform(-0.06, 0.06);
    const Eigen::Vector3d c(rng.uniform(1.0, W - 1.0), rng.uniform(1.0, D - 1.0), 0.0);
    const Eigen::Isometry3d tp = pose_of(yaw, c);
    std::vector<Eigen::Isometry3d> chair_poses;
    auto seat = [&](double x, double y, double face) {  // chair at table-local (x, y) facing angle `face`
      const double jitter = rng.chance(0.25) ? rng.uniform(-0.7, 0.7) : rng.uniform(-0.15, 0.15);
      chair_poses.push_back(tp * pose_of(face + jitter, Eigen::Vector3d(x, y, 0)));
    };
    if (round) {
      const int n = 3 + rng.index(3);
      const double r0 = tb.max().x() + rng.uniform(0.0, 0.1);
      for (int i = 0; i < n; ++i) {
        const double a = 2 * kPi * i / n + 0.3;
        const double r = r0 + rng.uniform(-0.05, 0.25);
        seat(r * std::cos(a), r * std::sin(a), a + kPi / 2);
      }
    } else {
      const double len = tb.max().x(), dep = tb.max().y();
      const int per_side = std::clamp(static_cast<int>((2 * len - 0.5) / 0.62), 1, 3);
      const double spacing = (2 * len - 0.5) / per_side;
      for (const double side : {-1.0, 1.0})
        for (int i = 0; i < per_side; ++i) {
          const double x = -len + 0.25 + spacing * (i + 0.5);
          seat(x, side * (dep + rng.uniform(-0.02, 0.3)), side > 0 ? kPi : 0.0);
        }
      if (rng.chance(0.5))
        for (const double side : {-1.0, 1.0}) seat(side * (len + rng.uniform(0.0, 0.3)), 0.0, side > 0 ? kPi / 2 : -kPi / 2);
    }
    std::vector<Footprint> fs{footprint(table, tp)};
    for (const auto& p : chair_poses) fs.push_back(footprint(chair, p));
    if (!free(fs, 0.1)) continue;
    // Chairs must not collide with one another (they may tuck under the table).
    bool clash = false;
    for (std::size_t i = 1; i < fs.size() && !clash; ++i)
      for (std::size_t j = i + 1; j < fs.size() && !clash; ++j) clash = overlap(fs[i], fs[j], 0.02);
    if (clash) continue;
    place(table, tp, table_slots);
    for (const auto& p : chair_poses) place(chair, p, chair_slots);
    occupied.insert(occupied.end(), fs.begin(), fs.end());
    if (rng.chance(0.7))
      clutter_on(tp, tb.max().z(), Eigen::AlignedBox2d(tb.min().head<2>().cast<double>() * 0.7, tb.max().head<2>().cast<double>() * 0.7),
                 1 + rng.index(3));
    return;
  }
}

void Builder::desk_group() {
  static const char* desks[] = {"pedestal-a", "frame-a"};
  const Model desk = make_desk(desks[rng.index(2)]);
  const Model chair = make_office_chair(rng.chance(0.5) ? "star-a" : "star-arms-a");
  const Model monitor = make_monitor(rng.chance(0.6) ? "flat-a" : "flat-wide-b");
  const Model keyboard = make_keyboard();
  const std::vector<int> desk_slots = {material(wood(rng)), material(rng.chance(0.5) ? wood(rng) : plastic(rng)), material(metal(rng))};
  const std::vector<int> chair_slots = {material(plain(rgb(34, 34, 36))), material(fabric(rng)), material(metal(rng))};
  const std::vector<int> monitor_slots = {material(plain(rgb(28, 28, 30))), material({rgb(14, 16, 22), Pattern::screen, 0.05f, 0.1f})};
  const std::vector<int> keyboard_slots = {material({rng.chance(0.7) ? rgb(40, 40, 42) : rgb(220, 220, 216), Pattern::keys, 0.1f, 0.019f})};
  const int count = rng.chance(0.4) ? 2 : 1;
  const Eigen::AlignedBox3f db = desk.bounds();
  const double top = db.max().z();
  for (int d = 0; d < count; ++d) {
    const auto pose = place_against_wall(desk);
    if (!pose) return;
    place(desk, *pose, desk_slots);
    const bool two = db.sizes().x() > 1.3f && rng.chance(0.3);
    for (int i = 0; i < (two ? 2 : 1); ++i) {
      const double x = two ? (i == 0 ? -0.3 : 0.3) : rng.uniform(-0.15, 0.15);
      const double yaw = two ? (i == 0 ? 0.2 : -0.2) : rng.uniform(-0.15, 0.15);
      place(monitor, *pose * pose_of(yaw, Eigen::Vector3d(x, db.min().y() + 0.14, top - 0.002)), monitor_slots);
    }
    place(keyboard, *pose * pose_of(rng.uniform(-0.08, 0.08), Eigen::Vector3d(rng.uniform(-0.1, 0.1), 0.06, top - 0.002)), keyboard_slots);
    clutter_on(*pose, top, Eigen::AlignedBox2d(Vector2d(db.min().x() + 0.08, 0.0), Vector2d(db.max().x() - 0.08, db.max().y() - 0.06)),
               1 + rng.index(3));
    // The office chair in front, turned a little.
    for (int attempt = 0; attempt < 10; ++attempt) {
      const Eigen::Isometry3d cp =
          *pose * pose_of(kPi + rng.uniform(-0.7, 0.7), Eigen::Vector3d(rng.uniform(-0.25, 0.25), db.max().y() + rng.uniform(0.15, 0.45), 0));
      const Footprint f = footprint(chair, cp);
      if (!free({f}, 0.03)) continue;
      place(chair, cp, chair_slots);
      occupied.push_back(f);
      break;
    }
    if (rng.chance(0.6)) {
      const Model bin = make_trash_can();
      const Eigen::Isometry3d bp = *pose * pose_of(0, Eigen::Vector3d((rng.chance(0.5) ? -1 : 1) * (db.max().x() + 0.2), db.min().y() + 0.18, 0));
      if (free({footprint(bin, bp)}, 0.03)) {
        place(bin, bp, {material(plastic(rng))});
        occupied.push_back(footprint(bin, bp));
      }
    }
  }
}

// Up to `count` small objects (cups, books, a desk lamp, a small plant) on a surface at height
// `top`, inside `area` of the surface's frame, not on one another.
void Builder::clutter_on(const Eigen::Isometry3d& surface, double top, const Eigen::AlignedBox2d& area, int count) {
  std::vector<Footprint> here;
  for (int n = 0, tries = 0; n < count && tries < 30; ++tries) {
    const int kind = rng.index(10);
    Model m = kind < 4 ? make_cup(rng.chance(0.5) ? "mug-a" : "mug-b")
              : kind < 7 ? make_book(rng.chance(0.5) ? "hardcover-a" : "paperback-b")
              : kind < 9 ? make_lamp("desk-a")
                         : make_plant("potted-c");
    const Eigen::Isometry3d local = pose_of(rng.uniform(-kPi, kPi), Eigen::Vector3d(rng.uniform(area.min().x(), area.max().x()),
                                                                                  rng.uniform(area.min().y(), area.max().y()), 0));
    Footprint f = footprint(m, local);
    bool clash = false;
    for (const Footprint& o : here) clash |= overlap(f, o, 0.02);
    const Eigen::Vector2d e = f.half.cwiseAbs() * 1.42;
    if (clash || (f.c - e).x() < area.min().x() || (f.c + e).x() > area.max().x() || (f.c - e).y() < area.min().y() ||
        (f.c + e).y() > area.max().y())
      continue;
    here.push_back(f);
    ++n;
    Eigen::Isometry3d p = local;
    p.translation().z() = top - 0.002;
    std::vector<int> slots;
    if (m.category == "cup") slots = {material(plain(pick<5>(rng, {rgb(236, 236, 230), rgb(60, 90, 140), rgb(170, 50, 40), rgb(230, 200, 80), rgb(40, 40, 40)}), 0.02f))};
    else if (m.category == "book") slots = {material(plain(pick<6>(rng, {rgb(150, 40, 36), rgb(40, 60, 110), rgb(40, 90, 60), rgb(220, 210, 180), rgb(30, 30, 30), rgb(200, 120, 40)}), 0.05f))};
    else if (m.category == "lamp") slots = {material(metal(rng)), material(plastic(rng))};
    else slots = {material(plain(rgb(220, 220, 214))), material({rgb(60, 110, 50), Pattern::foliage, 0.25f, 0.02f}), material(plain(rgb(70, 50, 36), 0.1f))};
    place(m, surface * p, slots);
    if (m.category == "book" && rng.chance(0.4)) {  // a second book on the first
      Eigen::Isometry3d q = p * pose_of(rng.uniform(-0.3, 0.3), Eigen::Vector3d(0, 0, m.bounds().max().z() - 0.003));
      place(make_book("paperback-b"), surface * q, {material(plain(pick<4>(rng, {rgb(180, 60, 50), rgb(60, 80, 130), rgb(230, 225, 200), rgb(90, 120, 70)}), 0.05f))});
    }
  }
}

void Builder::sofa_group() {
  const Model sofa = make_sofa(rng.chance(0.5) ? "2-seat-a" : "3-seat-a");
  const auto pose = place_against_wall(sofa);
  if (!pose) return;
  const int cushion = material(fabric(rng));
  place(sofa, *pose, {cushion, material({L.materials[cushion].albedo * 0.93f, Pattern::fabric, 0.06f, 0.01f}), material(wood(rng))});
  const Eigen::AlignedBox3f sb = sofa.bounds();
  const Model pillow = make_pillow();
  const int pillow_mat = material(fabric(rng));
  const int pillows = rng.index(3) + (sofa.name == "sofa/3-seat-a" ? 1 : 0);
  for (int i = 0; i < pillows; ++i) {
    const double x = (i == 0 ? -1 : 1) * (0.5 * sb.sizes().x() - 0.4) + (i == 2 ? -(0.5 * sb.sizes().x() - 0.4) : 0.0);
    Eigen::Isometry3d p = *pose * pose_of(rng.uniform(-0.3, 0.3), Eigen::Vector3d(x, -0.2, 0.44));
    p.rotate(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()));
    place(pillow, p, {pillow_mat});
  }
  if (rng.chance(0.8)) {
    const Model ct = make_coffee_table("low-a");
    const Eigen::Isometry3d cp = *pose * pose_of(rng.uniform(-0.08, 0.08), Eigen::Vector3d(rng.uniform(-0.1, 0.1), sb.max().y() + 0.6, 0));
    if (free({footprint(ct, cp)})) {
      place(ct, cp, {material(wood(rng))});
      occupied.push_back(footprint(ct, cp));
      if (rng.chance(0.6)) clutter_on(cp, ct.bounds().max().z(), Eigen::AlignedBox2d(Vector2d(-0.4, -0.2), Vector2d(0.4, 0.2)), 1 + rng.index(2));
    }
  }
  if (rng.chance(0.6)) {
    const Model lamp = make_lamp("floor-a");
    const Eigen::Isometry3d lp = *pose * pose_of(0, Eigen::Vector3d((rng.chance(0.5) ? -1 : 1) * (0.5 * sb.sizes().x() + 0.3), sb.min().y() + 0.25, 0));
    if (free({footprint(lamp, lp)}, 0.03)) {
      place(lamp, lp, {material(metal(rng)), material(plain(pick<3>(rng, {rgb(236, 228, 210), rgb(220, 220, 220), rgb(200, 180, 150)}), 0.03f))});
      occupied.push_back(footprint(lamp, lp));
    }
  }
  if (rng.chance(0.7)) {
    const Model picture = make_picture("framed-a");
    // Above the sofa: on the same wall as its back.
    const Eigen::Vector3d back = *pose * Eigen::Vector3d(0, sb.min().y(), 0);
    for (int k = 0; k < 4; ++k) {
      const Vector2d on = wall_point(k, k % 2 == 0 ? back.x() : back.y());
      if ((on - back.head<2>()).norm() > 0.1) continue;
      const double s = k % 2 == 0 ? back.x() : back.y(), z = rng.uniform(1.35, 1.6);
      if (!wall_span_free(k, s - 0.4, s + 0.4, z - 0.28, z + 0.28)) break;
      wall_items.push_back({k, s - 0.4, s + 0.4, z - 0.28, z + 0.28});
      place(picture, pose_of(wall_yaw(k), Eigen::Vector3d(on.x(), on.y(), z)),
            {material(wood(rng)), material({rgb(120, 130, 110), Pattern::painting, 0.5f, 0.08f})});
      break;
    }
  }
}

void Builder::fill_compartment(const Eigen::Isometry3d& shelf, const Eigen::AlignedBox3f& c) {
  const int id = new_instance("books", "books/row-" + std::to_string(++book_rows), shelf);
  const double width = c.sizes().x(), clear = c.sizes().z(), depth = c.sizes().y();
  const double fill = rng.uniform(0.3, 0.95) * width;
  double x = c.min().x() + (rng.chance(0.5) ? 0.0 : rng.uniform(0.0, width - fill));
  const double end = x + fill;
  static const std::array<Eigen::Vector3f, 8> covers = {rgb(150, 40, 36), rgb(40, 60, 110), rgb(40, 90, 60), rgb(220, 210, 180),
                                                        rgb(30, 30, 30), rgb(200, 120, 40), rgb(110, 40, 80), rgb(230, 230, 226)};
  while (true) {
    const double bw = rng.uniform(0.015, 0.045);
    if (x + bw > end) break;
    const double bh = std::min(clear - 0.012, clear * rng.uniform(0.55, 0.95)), bd = depth * rng.uniform(0.6, 0.9);
    Primitive p = box(V(static_cast<float>(x + 0.5 * bw), c.min().y() + static_cast<float>(0.5 * bd) + 0.004f, c.min().z() + static_cast<float>(0.5 * bh) - 0.003f),
                      V(static_cast<float>(0.5 * bw), static_cast<float>(0.5 * bd), static_cast<float>(0.5 * bh)), 0.002f, 0);
    transform(p, shelf.linear().cast<float>(), shelf.translation().cast<float>(), id,
              {material(plain(pick<8>(rng, covers), 0.04f))});
    L.sdf.add_solid(p);
    L.instances[id].bounds.extend(L.sdf.solids.back().bounds.cast<double>());
    x += bw + rng.uniform(0.0, 0.003);
  }
  L.surface_area += 2 * fill * clear * 0.8;
  if (L.instances[id].bounds.isEmpty()) L.instances.pop_back();
}

void Builder::shelves() {
  const std::string variant = rng.chance(0.5) ? "tall-a" : "wide-b";
  const Model shelf = make_bookshelf(variant);
  const std::vector<int> slots = {material(rng.chance(0.6) ? wood(rng) : plain(rgb(236, 236, 232), 0.02f))};
  const int count = rng.chance(0.5) ? 2 : 1;
  std::optional<Eigen::Isometry3d> first;
  for (int i = 0; i < count; ++i) {
    std::optional<Eigen::Isometry3d> pose;
    if (first) {  // the same model beside the first one
      const Eigen::Isometry3d p = *first * pose_of(0, Eigen::Vector3d(shelf.bounds().sizes().x() + 0.01, 0, 0));
      const Footprint f = footprint(shelf, p);
      if (free({f}, 0.005)) {
        occupied.push_back(f);
        pose = p;
      }
    } else {
      pose = place_against_wall(shelf);
    }
    if (!pose) return;
    if (!first) first = pose;
    place(shelf, *pose, slots);
    for (const auto& c : bookshelf_compartments(variant))
      if (rng.chance(0.85)) fill_compartment(*pose, c);
  }
}

void Builder::cabinets() {
  const int count = 1 + (rng.chance(0.4) ? 1 : 0);
  for (int i = 0; i < count; ++i) {
    const Model cab = make_cabinet(rng.chance(0.5) ? "2-door-a" : "drawers-a");
    const auto pose = place_against_wall(cab);
    if (!pose) continue;
    const int body = material(rng.chance(0.5) ? wood(rng) : plain(pick<3>(rng, {rgb(230, 230, 226), rgb(120, 124, 128), rgb(200, 190, 170)}), 0.02f));
    place(cab, *pose, {body, material(metal(rng)), body});
    const Eigen::AlignedBox3f b = cab.bounds();
    if (rng.chance(0.6))
      clutter_on(*pose, b.max().z(), Eigen::AlignedBox2d(Vector2d(b.min().x() + 0.1, b.min().y() + 0.1), Vector2d(b.max().x() - 0.1, b.max().y() - 0.1)),
                 1 + rng.index(2));
  }
}

void Builder::small_things() {
  // Plants (sometimes the same model twice), boxes (some stacked), a spare chair of another variant.
  const std::string plant_variant = rng.chance(0.5) ? "potted-a" : "potted-b";
  const std::vector<int> plant_slots = {material(plain(pick<3>(rng, {rgb(168, 92, 62), rgb(226, 224, 218), rgb(60, 60, 64)}), 0.04f)),
                                        material({rgb(58, 104, 46), Pattern::foliage, 0.28f, 0.025f}), material(plain(rgb(66, 48, 34), 0.12f))};
  for (int i = 0, n = 1 + rng.index(3); i < n; ++i) {
    const Model plant = make_plant(i == 2 ? (plant_variant == "potted-a" ? "potted-b" : "potted-a") : plant_variant);
    if (const auto pose = place_against_wall(plant)) place(plant, *pose * pose_of(rng.uniform(-kPi, kPi), Eigen::Vector3d(0, 0, 0)), plant_slots);
  }
  static const char* boxes[] = {"cardboard-a", "cardboard-b", "cardboard-c"};
  for (int i = 0, n = rng.index(4); i < n; ++i) {
    const Model b = make_box(boxes[rng.index(3)]);
    const auto pose = place_against_wall(b);
    if (!pose) continue;
    const int cardboard = material({pick<2>(rng, {rgb(160, 122, 80), rgb(176, 140, 96)}), Pattern::plain, 0.06f, 0.05f});
    const Eigen::Isometry3d p = *pose * pose_of(rng.uniform(-0.1, 0.1), Eigen::Vector3d::Zero());
    place(b, p, {cardboard});
    if (rng.chance(0.4)) {
      const Model top = make_box("cardboard-c");
      place(top, p * pose_of(rng.uniform(-0.4, 0.4), Eigen::Vector3d(0, 0, b.bounds().max().z() - 0.003)), {cardboard});
    }
  }
  if (rng.chance(0.7)) {
    const Model chair = make_chair(rng.chance(0.5) ? "arms-a" : "armless-b");
    if (const auto pose = place_against_wall(chair))
      place(chair, *pose * pose_of(rng.uniform(-0.3, 0.3), Eigen::Vector3d(0, 0.05, 0)),
            {material(chair.name == "chair/armless-b" ? metal(rng) : wood(rng)), material(chair.name == "chair/armless-b" ? plastic(rng) : fabric(rng))});
  }
  if (rng.chance(0.35)) {
    const Model board = make_whiteboard();
    if (const auto pose = hang_on_wall(board, 1.45)) place(board, *pose, {material(plain(rgb(244, 244, 242), 0.01f)), material(metal(rng))});
  }
  for (int i = 0, n = rng.index(3); i < n; ++i) {
    const Model picture = make_picture(rng.chance(0.5) ? "framed-a" : "framed-b");
    if (const auto pose = hang_on_wall(picture, rng.uniform(1.4, 1.7)))
      place(picture, *pose, {material(rng.chance(0.5) ? wood(rng) : plain(rgb(30, 30, 30))),
                             material({pick<3>(rng, {rgb(120, 130, 110), rgb(150, 110, 90), rgb(90, 110, 150)}), Pattern::painting, 0.5f, 0.08f})});
  }
}

void Builder::furnish() {
  // Large groups first, in a random order, then the small things that fill the gaps.
  std::vector<std::function<void()>> groups;
  if (rng.chance(0.9)) groups.emplace_back([this] { table_group(); });
  if (rng.chance(0.8)) groups.emplace_back([this] { desk_group(); });
  if (W * D > 18 && rng.chance(0.7)) groups.emplace_back([this] { sofa_group(); });
  if (rng.chance(0.85)) groups.emplace_back([this] { shelves(); });
  if (rng.chance(0.7)) groups.emplace_back([this] { cabinets(); });
  for (std::size_t i = groups.size(); i > 1; --i) std::swap(groups[i - 1], groups[static_cast<std::size_t>(rng.index(static_cast<int>(i)))]);
  for (auto& g : groups) g();
  small_things();
}

}  // namespace

Layout build_layout(std::uint64_t seed, double h_hint, bool ceiling, bool back_faces, double broken_thin_parts) {
  Rng rng(seed);
  Rng breaks = rng.fork(0xb0b);
  Layout layout;
  Builder b(layout, rng, breaks, broken_thin_parts);
  b.W = rng.uniform(4.0, 8.0);
  b.D = rng.uniform(3.0, 6.0);
  b.H = rng.uniform(2.5, 3.0);
  const double t = std::max(rng.uniform(0.12, 0.2), 3.0 * h_hint);
  b.build_room(t, ceiling, back_faces);
  b.furnish();
  layout.room = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(b.W, b.D, b.H));
  layout.wall_thickness = t;
  layout.ceiling = ceiling;
  return layout;
}

}  // namespace sm::algo::scene
