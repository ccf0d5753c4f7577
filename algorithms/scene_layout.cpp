// The room: floor, walls with a door and windows cut out, ceiling; then the furnishing
// (scene_furnish.cpp) and the entry point.
#include "algorithms/scene_layout.hpp"

#include <algorithm>
#include <cmath>

namespace sm::algo::scene {

namespace layout {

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

}  // namespace layout

Layout build_layout(std::uint64_t seed, double h_hint, bool ceiling, bool back_faces, double broken_thin_parts,
                    bool pushed_together) {
  Rng rng(seed);
  Rng breaks = rng.fork(0xb0b);
  Layout layout;
  layout::Builder b(layout, rng, breaks, broken_thin_parts);
  // Its own stream, made without drawing from `rng`: the default scene stays as it was.
  Rng pushes(seed * 0x9e3779b97f4a7c15ull ^ 0x70c4ed);
  if (pushed_together) b.pushes = &pushes;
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
