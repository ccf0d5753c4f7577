// The catalogue of parametric furniture models (object frame: x right, y front, z up, origin on
// the floor under the footprint centre; parts that stand on the floor reach 5 mm below it so the
// union merges them with the floor as in a real scan). Units: metres.
#include "algorithms/scene_models.hpp"

#include <stdexcept>

namespace sm::algo::scene {

namespace {

using V = Eigen::Vector3f;
constexpr float kPi = 3.14159265358979f;
constexpr float kSink = 0.005f;  // how far floor-standing parts reach into the floor

Model model(const std::string& category, const std::string& variant, int slots) {
  Model m;
  m.category = category;
  m.name = category + "/" + variant;
  m.slots = slots;
  return m;
}

Primitive thin_wall(Primitive hole, float wall) {
  hole.detail = wall;
  return hole;
}

void add(Model& m, const Primitive& p, bool thin = false) { m.solids.push_back({p, {}, thin}); }
void add(Model& m, const Primitive& p, std::vector<Primitive> holes) { m.solids.push_back({p, std::move(holes), false}); }

// A vertical leg of a square or round section from the floor up to z_top.
void leg(Model& m, float x, float y, float z_top, float half_width, int slot, bool round) {
  const float hh = 0.5f * (z_top + kSink);
  const V c(x, y, z_top - hh);
  add(m, round ? cylinder(c, half_width, hh, 0.0f, slot) : box(c, V(half_width, half_width, hh), 0.003f, slot), true);
}

[[noreturn]] void unknown(const std::string& what) { throw std::invalid_argument("unknown scene model " + what); }

}  // namespace

// ---- palettes ----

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
Material plain(const Eigen::Vector3f& c, float grain, float scale) {
  return {c, Pattern::plain, grain, scale};
}

Eigen::AlignedBox3f Model::bounds() const {
  Eigen::AlignedBox3f b;
  for (const auto& s : solids) b.extend(primitive_bounds(s.body));
  return b;
}

Eigen::Matrix3f rot_x(float a) { return Eigen::AngleAxisf(a, V::UnitX()).toRotationMatrix(); }
Eigen::Matrix3f rot_y(float a) { return Eigen::AngleAxisf(a, V::UnitY()).toRotationMatrix(); }
Eigen::Matrix3f rot_z(float a) { return Eigen::AngleAxisf(a, V::UnitZ()).toRotationMatrix(); }

Primitive box(const V& c, const V& half, float round, int slot, const Eigen::Matrix3f& r) {
  Primitive p;
  p.shape = Shape::box;
  p.params << half, std::min(round, half.minCoeff());
  p.rotation = r;
  p.center = c;
  p.material = slot;
  return p;
}

Primitive cylinder(const V& c, float radius, float half_height, float round, int slot, const Eigen::Matrix3f& r) {
  Primitive p;
  p.shape = Shape::cylinder;
  p.params << radius, half_height, std::min({round, radius, half_height}), 0.0f;
  p.rotation = r;
  p.center = c;
  p.material = slot;
  return p;
}

Primitive cone(const V& c, float r_bottom, float r_top, float half_height, int slot) {
  Primitive p;
  p.shape = Shape::cone;
  p.params << r_bottom, r_top, half_height, 0.0f;
  p.center = c;
  p.material = slot;
  return p;
}

Primitive ellipsoid(const V& c, const V& radii, int slot, const Eigen::Matrix3f& r) {
  Primitive p;
  p.shape = Shape::ellipsoid;
  p.params << radii, 0.0f;
  p.rotation = r;
  p.center = c;
  p.material = slot;
  return p;
}

Primitive capsule(const V& a, const V& b, float radius, int slot) {
  Primitive p;
  p.shape = Shape::capsule;
  const V axis = b - a;
  p.params << radius, 0.5f * axis.norm(), 0.0f, 0.0f;
  p.rotation = Eigen::Quaternionf::FromTwoVectors(V::UnitZ(), axis.normalized()).toRotationMatrix();
  p.center = 0.5f * (a + b);
  p.material = slot;
  return p;
}

Primitive torus(const V& c, float major, float minor, int slot, const Eigen::Matrix3f& r) {
  Primitive p;
  p.shape = Shape::torus;
  p.params << major, minor, 0.0f, 0.0f;
  p.rotation = r;
  p.center = c;
  p.material = slot;
  return p;
}

// Slots: 0 frame (wood or metal), 1 seat and back (fabric or plastic).
Model make_chair(const std::string& variant) {
  Model m = model("chair", variant, 2);
  if (variant == "armless-a" || variant == "arms-a") {
    const bool arms = variant == "arms-a";
    const float lx = 0.19f, ly = 0.18f, w = 0.018f;
    add(m, box(V(0, 0, 0.445f), V(0.22f, 0.21f, 0.015f), 0.005f, 0));          // seat board
    add(m, box(V(0, 0.01f, 0.475f), V(0.205f, 0.19f, 0.02f), 0.015f, 1));      // cushion
    for (const float sx : {-lx, lx}) {
      leg(m, sx, ly, arms ? 0.66f : 0.43f, w, 0, false);                       // front legs (arm posts)
      leg(m, sx, -ly, 0.88f, w, 0, false);                                     // back legs and posts
      add(m, box(V(sx, 0, 0.15f), V(0.01f, ly - w, 0.012f), 0.0f, 0), true);   // side stretchers
      if (arms) add(m, box(V(sx, -0.01f, 0.675f), V(0.028f, 0.215f, 0.015f), 0.008f, 0));
    }
    add(m, box(V(0, -ly, 0.84f), V(lx, 0.012f, 0.04f), 0.004f, 0));            // top rail
    add(m, box(V(0, -ly, 0.62f), V(lx, 0.01f, 0.022f), 0.004f, 0));            // lower rail
    for (const float sx : {-0.085f, 0.0f, 0.085f}) add(m, box(V(sx, -ly, 0.72f), V(0.016f, 0.008f, 0.09f), 0, 0), true);
  } else if (variant == "armless-b") {
    // Café chair: splayed metal legs, moulded seat and reclined back shell.
    for (const float sx : {-1.0f, 1.0f}) {
      add(m, capsule(V(sx * 0.21f, 0.21f, -kSink + 0.011f), V(sx * 0.18f, 0.17f, 0.44f), 0.011f, 0), true);
      add(m, capsule(V(sx * 0.21f, -0.21f, -kSink + 0.011f), V(sx * 0.18f, -0.17f, 0.44f), 0.011f, 0), true);
      add(m, capsule(V(sx * 0.18f, -0.17f, 0.44f), V(sx * 0.18f, -0.25f, 0.86f), 0.01f, 0), true);
    }
    add(m, box(V(0, 0, 0.455f), V(0.23f, 0.22f, 0.015f), 0.012f, 1));
    add(m, box(V(0, -0.235f, 0.71f), V(0.22f, 0.012f, 0.17f), 0.01f, 1, rot_x(-0.17f)));
  } else {
    unknown("chair/" + variant);
  }
  return m;
}

// Slots: 0 black plastic, 1 upholstery, 2 chrome.
Model make_office_chair(const std::string& variant) {
  if (variant != "star-a" && variant != "star-arms-a") unknown("office chair/" + variant);
  Model m = model("office chair", variant, 3);
  for (int k = 0; k < 5; ++k) {
    const float a = 2 * kPi * k / 5 + kPi / 10;
    const V dir(std::cos(a), std::sin(a), 0);
    add(m, box(V(0, 0, 0.085f) + 0.16f * dir, V(0.16f, 0.02f, 0.016f), 0.008f, 0, rot_z(a)));
    add(m, ellipsoid(V(0, 0, 0.028f - kSink) + 0.3f * dir, V::Constant(0.028f), 0));  // caster
    add(m, capsule(V(0, 0, 0.03f) + 0.3f * dir, V(0, 0, 0.085f) + 0.3f * dir, 0.009f, 0), true);
  }
  add(m, cylinder(V(0, 0, 0.085f), 0.045f, 0.028f, 0.005f, 0));
  add(m, cylinder(V(0, 0, 0.27f), 0.022f, 0.17f, 0.0f, 2), true);  // gas lift
  add(m, box(V(0, 0, 0.43f), V(0.1f, 0.11f, 0.025f), 0.005f, 0));
  add(m, box(V(0, 0, 0.485f), V(0.25f, 0.24f, 0.045f), 0.035f, 1));
  add(m, capsule(V(0, -0.15f, 0.44f), V(0, -0.27f, 0.62f), 0.022f, 0));
  add(m, box(V(0, -0.29f, 0.84f), V(0.23f, 0.035f, 0.25f), 0.03f, 1, rot_x(-0.12f)));
  if (variant == "star-arms-a")
    for (const float sx : {-0.26f, 0.26f}) {
      add(m, box(V(sx, -0.02f, 0.57f), V(0.015f, 0.03f, 0.1f), 0.005f, 0));
      add(m, box(V(sx, 0.0f, 0.675f), V(0.035f, 0.13f, 0.015f), 0.012f, 0));
    }
  return m;
}

// Slots: 0 top, 1 legs.
Model make_table(const std::string& variant) {
  Model m = model("table", variant, 2);
  if (variant == "rect-a") {
    add(m, box(V(0, 0, 0.72f), V(0.8f, 0.45f, 0.02f), 0.005f, 0));
    for (const float s : {-1.0f, 1.0f}) {
      add(m, box(V(0, s * 0.39f, 0.65f), V(0.69f, 0.012f, 0.05f), 0.0f, 0));
      add(m, box(V(s * 0.72f, 0, 0.65f), V(0.012f, 0.36f, 0.05f), 0.0f, 0));
      for (const float t : {-1.0f, 1.0f}) leg(m, s * 0.72f, t * 0.39f, 0.70f, 0.03f, 1, false);
    }
  } else if (variant == "rect-b") {
    add(m, box(V(0, 0, 0.73f), V(1.0f, 0.5f, 0.02f), 0.01f, 0));
    for (const float s : {-1.0f, 1.0f}) {
      add(m, box(V(s * 0.88f, 0, 0.69f), V(0.02f, 0.42f, 0.02f), 0.0f, 1));
      for (const float t : {-1.0f, 1.0f}) leg(m, s * 0.88f, t * 0.4f, 0.71f, 0.025f, 1, true);
    }
  } else if (variant == "round-a") {
    add(m, cylinder(V(0, 0, 0.73f), 0.55f, 0.02f, 0.008f, 0));
    add(m, cylinder(V(0, 0, 0.37f), 0.05f, 0.34f, 0.0f, 1), true);
    add(m, cone(V(0, 0, 0.03f), 0.3f, 0.2f, 0.035f, 1));
  } else {
    unknown("table/" + variant);
  }
  return m;
}

// Slots: 0 top and panels, 1 pedestal or frame, 2 handles.
Model make_desk(const std::string& variant) {
  Model m = model("desk", variant, 3);
  if (variant == "pedestal-a") {
    add(m, box(V(0, 0, 0.725f), V(0.7f, 0.35f, 0.015f), 0.004f, 0));
    std::vector<Primitive> seams;
    for (const float z : {0.25f, 0.48f}) seams.push_back(thin_wall(box(V(0.48f, 0.33f, z), V(0.19f, 0.012f, 0.005f), 0, 1), 0.01f));
    add(m, box(V(0.48f, 0, 0.355f), V(0.2f, 0.33f, 0.36f), 0.003f, 1), seams);
    for (const float z : {0.19f, 0.42f, 0.65f})
      add(m, capsule(V(0.43f, 0.334f, z), V(0.53f, 0.334f, z), 0.007f, 2), true);
    add(m, box(V(-0.68f, 0, 0.355f), V(0.02f, 0.33f, 0.36f), 0.003f, 0));
    add(m, box(V(-0.1f, -0.31f, 0.5f), V(0.56f, 0.01f, 0.2f), 0.0f, 0));
  } else if (variant == "frame-a") {
    add(m, box(V(0, 0, 0.735f), V(0.6f, 0.3f, 0.015f), 0.004f, 0));
    for (const float s : {-1.0f, 1.0f}) {
      add(m, box(V(0, s * 0.26f, 0.70f), V(0.56f, 0.015f, 0.02f), 0.0f, 1));
      add(m, box(V(s * 0.56f, 0, 0.70f), V(0.015f, 0.26f, 0.02f), 0.0f, 1));
      for (const float t : {-1.0f, 1.0f}) leg(m, s * 0.56f, t * 0.26f, 0.72f, 0.02f, 1, false);
    }
  } else {
    unknown("desk/" + variant);
  }
  return m;
}

// Slots: 0 upholstery, 1 cushions, 2 feet.
Model make_sofa(const std::string& variant) {
  int seats = 0;
  if (variant == "2-seat-a") seats = 2;
  else if (variant == "3-seat-a") seats = 3;
  else unknown("sofa/" + variant);
  Model m = model("sofa", variant, 3);
  const float w = seats == 2 ? 1.55f : 2.1f, arm = 0.18f;
  for (const float s : {-1.0f, 1.0f}) {
    for (const float t : {-1.0f, 1.0f}) leg(m, s * (0.5f * w - 0.08f), t * 0.36f, 0.11f, 0.025f, 2, true);
    add(m, box(V(s * (0.5f * w - 0.5f * arm), 0, 0.41f), V(0.5f * arm, 0.44f, 0.21f), 0.05f, 0));
  }
  add(m, box(V(0, 0, 0.22f), V(0.5f * w, 0.44f, 0.12f), 0.02f, 0));
  const float inner = w - 2 * arm, cw = inner / seats;
  for (int i = 0; i < seats; ++i) {
    const float x = -0.5f * inner + cw * (i + 0.5f);
    add(m, box(V(x, 0.06f, 0.39f), V(0.5f * cw - 0.006f, 0.33f, 0.065f), 0.04f, 1));
    add(m, box(V(x, -0.3f, 0.62f), V(0.5f * cw - 0.006f, 0.09f, 0.22f), 0.06f, 1, rot_x(-0.16f)));
  }
  add(m, box(V(0, -0.39f, 0.58f), V(0.5f * w - arm, 0.05f, 0.27f), 0.03f, 0));
  return m;
}

// Slot 0: wood.
Model make_coffee_table(const std::string& variant) {
  if (variant != "low-a") unknown("coffee table/" + variant);
  Model m = model("coffee table", variant, 1);
  add(m, box(V(0, 0, 0.40f), V(0.5f, 0.275f, 0.02f), 0.006f, 0));
  add(m, box(V(0, 0, 0.12f), V(0.45f, 0.225f, 0.01f), 0.0f, 0));
  for (const float s : {-1.0f, 1.0f})
    for (const float t : {-1.0f, 1.0f}) leg(m, s * 0.45f, t * 0.225f, 0.38f, 0.025f, 0, false);
  return m;
}

namespace {
struct ShelfShape {
  float w, d, h;
  int rows, columns;
};
ShelfShape shelf_shape(const std::string& variant) {
  if (variant == "tall-a") return {0.8f, 0.32f, 1.8f, 5, 1};
  if (variant == "wide-b") return {1.2f, 0.36f, 1.15f, 3, 2};
  unknown("bookshelf/" + variant);
}
}  // namespace

std::vector<Eigen::AlignedBox3f> bookshelf_compartments(const std::string& variant) {
  const ShelfShape s = shelf_shape(variant);
  const float t = 0.02f, back = 0.012f, plinth = 0.06f;
  const float z0 = plinth + t, pitch = (s.h - t - z0) / s.rows;
  const float cw = (s.w - t * (s.columns + 1)) / s.columns;
  std::vector<Eigen::AlignedBox3f> out;
  for (int r = 0; r < s.rows; ++r)
    for (int c = 0; c < s.columns; ++c) {
      const float x0 = -0.5f * s.w + t + c * (cw + t), zb = z0 + r * pitch;
      out.emplace_back(V(x0, -0.5f * s.d + back, zb), V(x0 + cw, 0.5f * s.d, zb + pitch - t));
    }
  return out;
}

// Slot 0: carcass. The compartments are holes open at the front; the plinth is recessed.
Model make_bookshelf(const std::string& variant) {
  const ShelfShape s = shelf_shape(variant);
  Model m = model("bookshelf", variant, 1);
  std::vector<Primitive> holes;
  for (const auto& c : bookshelf_compartments(variant)) {
    Eigen::AlignedBox3f open = c;
    open.max().y() += 0.05f;  // through the front face
    holes.push_back(box(open.center(), 0.5f * open.sizes(), 0.0f, 0));
  }
  holes.push_back(box(V(0, 0.5f * s.d, 0.0f), V(0.5f * s.w - 0.02f, 0.03f, 0.06f), 0.0f, 0));
  add(m, box(V(0, 0, 0.5f * (s.h - kSink)), V(0.5f * s.w, 0.5f * s.d, 0.5f * (s.h + kSink)), 0.003f, 0), holes);
  return m;
}

// Slots: 0 carcass and doors, 1 handles, 2 top.
Model make_cabinet(const std::string& variant) {
  Model m = model("cabinet", variant, 3);
  const bool doors = variant == "2-door-a";
  if (!doors && variant != "drawers-a") unknown("cabinet/" + variant);
  const float w = doors ? 0.8f : 1.2f, d = doors ? 0.45f : 0.5f, h = doors ? 0.9f : 0.75f;
  const float front = 0.5f * d;
  std::vector<Primitive> holes;
  holes.push_back(box(V(0, front, 0.02f), V(0.5f * w - 0.01f, 0.04f, 0.05f), 0, 0));  // toe kick
  if (doors) {
    holes.push_back(thin_wall(box(V(0, front, 0.5f * h), V(0.005f, 0.012f, 0.5f * h - 0.1f), 0, 0), 0.01f));
    for (const float sx : {-0.04f, 0.04f})
      add(m, capsule(V(sx, front + 0.004f, 0.5f * h + 0.05f), V(sx, front + 0.004f, 0.5f * h + 0.2f), 0.008f, 1), true);
  } else {
    for (int i = 1; i < 3; ++i)
      holes.push_back(thin_wall(box(V(0, front, 0.08f + i * (h - 0.1f) / 3), V(0.5f * w - 0.03f, 0.012f, 0.005f), 0, 0), 0.01f));
    for (int i = 0; i < 3; ++i) {
      const float z = 0.08f + (i + 0.75f) * (h - 0.1f) / 3;
      add(m, capsule(V(-0.1f, front + 0.004f, z), V(0.1f, front + 0.004f, z), 0.008f, 1), true);
    }
  }
  add(m, box(V(0, 0, 0.5f * (h - kSink) - 0.01f), V(0.5f * w, 0.5f * d, 0.5f * (h + kSink) - 0.01f), 0.004f, 0), holes);
  add(m, box(V(0, 0, h - 0.01f), V(0.5f * w + 0.01f, 0.5f * d + 0.01f, 0.013f), 0.004f, 2));
  return m;
}

// Object frame origin on the desk top. Slots: 0 housing, 1 screen.
Model make_monitor(const std::string& variant) {
  Model m = model("monitor", variant, 2);
  const bool wide = variant == "flat-wide-b";
  if (!wide && variant != "flat-a") unknown("monitor/" + variant);
  const float hw = wide ? 0.31f : 0.27f, hh = wide ? 0.185f : 0.17f, zc = wide ? 0.36f : 0.33f;
  add(m, box(V(0, 0.02f, 0.006f), V(0.11f, 0.09f, 0.008f), 0.004f, 0));
  add(m, box(V(0, -0.02f, 0.5f * zc), V(0.025f, 0.012f, 0.5f * zc), 0.004f, 0, rot_x(0.05f)));
  add(m, box(V(0, -0.005f, zc), V(hw, 0.018f, hh), 0.006f, 0));
  add(m, box(V(0, 0.0135f, zc + 0.005f), V(hw - 0.012f, 0.0015f, hh - 0.02f), 0.0f, 1));
  return m;
}

// Origin on the desk top. Slot 0: keys and housing.
Model make_keyboard() {
  Model m = model("keyboard", "flat-a", 1);
  add(m, box(V(0, 0, 0.011f), V(0.22f, 0.07f, 0.013f), 0.004f, 0, rot_x(0.04f)));
  return m;
}

// Origin on the supporting surface. Slots: 0 glaze.
Model make_cup(const std::string& variant) {
  Model m = model("cup", variant, 1);
  const bool tall = variant == "mug-b";
  if (!tall && variant != "mug-a") unknown("cup/" + variant);
  const float r = tall ? 0.036f : 0.041f, h = tall ? 0.11f : 0.095f;
  add(m, cylinder(V(0, 0, 0.5f * (h - kSink)), r, 0.5f * (h + kSink), 0.003f, 0),
      {thin_wall(cylinder(V(0, 0, 0.008f + 0.1f), r - 0.007f, 0.1f, 0.0f, 0), 0.007f)});
  add(m, torus(V(r, 0, 0.5f * h), 0.024f, 0.006f, 0, rot_x(0.5f * kPi)),
      {box(V(r - 0.052f, 0, 0.5f * h), V(0.05f, 0.05f, 0.05f), 0.0f, 0)});
  return m;
}

// Lying flat, origin on the supporting surface. Slot 0: cover.
Model make_book(const std::string& variant) {
  Model m = model("book", variant, 1);
  if (variant == "hardcover-a") add(m, box(V(0, 0, 0.016f), V(0.115f, 0.08f, 0.018f), 0.002f, 0));
  else if (variant == "paperback-b") add(m, box(V(0, 0, 0.009f), V(0.1f, 0.065f, 0.011f), 0.002f, 0));
  else unknown("book/" + variant);
  return m;
}

// Slots: 0 metal, 1 shade.
Model make_lamp(const std::string& variant) {
  Model m = model("lamp", variant, 2);
  if (variant == "floor-a") {
    add(m, cylinder(V(0, 0, 0.0125f), 0.15f, 0.0175f, 0.005f, 0));
    add(m, cylinder(V(0, 0, 0.8f), 0.012f, 0.78f, 0.0f, 0), true);
    add(m, cone(V(0, 0, 1.55f), 0.22f, 0.15f, 0.15f, 1), {thin_wall(cone(V(0, 0, 1.55f), 0.2257f, 0.1323f, 0.2f, 1), 0.006f)});
  } else if (variant == "desk-a") {
    add(m, cylinder(V(0, -0.05f, 0.01f), 0.08f, 0.014f, 0.004f, 0));
    add(m, capsule(V(0, -0.05f, 0.02f), V(0, -0.02f, 0.36f), 0.009f, 0), true);
    add(m, capsule(V(0, -0.02f, 0.36f), V(0, 0.16f, 0.40f), 0.009f, 0), true);
    add(m, cone(V(0, 0.18f, 0.37f), 0.07f, 0.03f, 0.05f, 1), {thin_wall(cone(V(0, 0.18f, 0.35f), 0.0717f, 0.0317f, 0.05f, 1), 0.006f)});
  } else {
    unknown("lamp/" + variant);
  }
  return m;
}

// Slots: 0 pot, 1 foliage, 2 soil. The foliage comes from a fixed seed per variant.
Model make_plant(const std::string& variant) {
  Model m = model("plant", variant, 3);
  float pot_r = 0.0f, pot_h = 0.0f, crown_lo = 0.0f, crown_hi = 0.0f, spread = 0.0f, leaf = 0.0f;
  int clusters = 0;
  std::uint64_t seed = 0;
  if (variant == "potted-a") { pot_r = 0.13f; pot_h = 0.3f; crown_lo = 0.4f; crown_hi = 0.85f; spread = 0.22f; leaf = 0.13f; clusters = 14; seed = 11; }
  else if (variant == "potted-b") { pot_r = 0.17f; pot_h = 0.36f; crown_lo = 0.9f; crown_hi = 1.6f; spread = 0.3f; leaf = 0.15f; clusters = 18; seed = 12; }
  else if (variant == "potted-c") { pot_r = 0.065f; pot_h = 0.1f; crown_lo = 0.13f; crown_hi = 0.24f; spread = 0.07f; leaf = 0.055f; clusters = 7; seed = 13; }
  else unknown("plant/" + variant);
  add(m, cone(V(0, 0, 0.5f * (pot_h - kSink)), 0.75f * pot_r, pot_r, 0.5f * (pot_h + kSink), 0),
      {thin_wall(cylinder(V(0, 0, pot_h - 0.02f + 0.2f), pot_r - 0.012f, 0.2f, 0.0f, 2), 0.012f)});
  Rng rng(seed);
  const V stem_base(0, 0, pot_h - 0.03f);
  if (crown_lo > 0.5f) add(m, capsule(stem_base, V(0, 0, crown_lo + 0.1f), 0.018f, 1), true);
  for (int i = 0; i < clusters; ++i) {
    const float t = static_cast<float>(rng.uniform());
    const float z = crown_lo + (crown_hi - crown_lo) * t;
    const float a = static_cast<float>(rng.uniform(0, 2 * kPi));
    const float rad = spread * std::sqrt(static_cast<float>(rng.uniform())) * (1.0f - 0.5f * t);
    const V c(rad * std::cos(a), rad * std::sin(a), z);
    const float s = leaf * static_cast<float>(rng.uniform(0.6, 1.0));
    add(m, ellipsoid(c, V(s, s * static_cast<float>(rng.uniform(0.7, 1.0)), s * 0.7f), 1, rot_z(a)));
    if (i % 3 == 0) add(m, capsule(stem_base, c, 0.006f, 1), true);
  }
  return m;
}

// Slot 0: cardboard.
Model make_box(const std::string& variant) {
  V half = V::Zero();
  if (variant == "cardboard-a") half = {0.2f, 0.15f, 0.15f};
  else if (variant == "cardboard-b") half = {0.25f, 0.18f, 0.16f};
  else if (variant == "cardboard-c") half = {0.15f, 0.15f, 0.125f};
  else unknown("box/" + variant);
  Model m = model("box", variant, 1);
  add(m, box(V(0, 0, half.z() - kSink), half, 0.006f, 0),
      {thin_wall(box(V(0, 0, 2 * half.z() - kSink), V(half.x() - 0.01f, 0.003f, 0.004f), 0.0f, 0), 0.006f)});
  return m;
}

// Slot 0: plastic.
Model make_trash_can() {
  Model m = model("trash can", "round-a", 1);
  add(m, cylinder(V(0, 0, 0.175f), 0.14f, 0.18f, 0.005f, 0), {thin_wall(cylinder(V(0, 0, 0.35f), 0.13f, 0.33f, 0.0f, 0), 0.01f)});
  return m;
}

// Standing on its lower edge. Slot 0: fabric.
Model make_pillow() {
  Model m = model("pillow", "square-a", 1);
  add(m, box(V(0, 0, 0.2f), V(0.2f, 0.065f, 0.2f), 0.06f, 0));
  return m;
}

// Wall items: origin at the centre of the back face on the wall, y out of the wall.
// Slots: 0 frame, 1 canvas (recessed).
Model make_picture(const std::string& variant) {
  Model m = model("picture", variant, 2);
  V half = V::Zero();
  if (variant == "framed-a") half = {0.4f, 0.015f, 0.28f};
  else if (variant == "framed-b") half = {0.25f, 0.015f, 0.33f};
  else unknown("picture/" + variant);
  add(m, box(V(0, half.y() - kSink, 0), half, 0.003f, 0),
      {box(V(0, 2 * half.y() - kSink, 0), V(half.x() - 0.035f, 0.008f, half.z() - 0.035f), 0.0f, 1)});
  return m;
}

// Slots: 0 board, 1 aluminium frame and tray.
Model make_whiteboard() {
  Model m = model("whiteboard", "wall-a", 2);
  add(m, box(V(0, 0.012f - kSink, 0), V(0.9f, 0.012f, 0.6f), 0.003f, 1),
      {box(V(0, 0.024f - kSink, 0), V(0.885f, 0.006f, 0.585f), 0.0f, 0)});
  add(m, box(V(0, 0.03f, -0.6f), V(0.3f, 0.03f, 0.01f), 0.003f, 1));
  return m;
}

}  // namespace sm::algo::scene
