#pragma once
// Internal to the scene generator: the random source, materials, the catalogue of parametric
// furniture models, and the room layout that places them.
//
// A model is built in its object frame: x to the right, y to the front (the side a person faces
// or uses), z up, origin on the floor under the centre of its footprint. A model name always
// means the same geometry; variants of a category have different names.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/scene_sdf.hpp"

namespace sm::algo::scene {

// SplitMix64 with explicit conversions: the same numbers on every platform and standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed ^ 0x6a09e667f3bcc909ull) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int index(int n) { return static_cast<int>(uniform() * n); }  // 0..n-1
  bool chance(double p) { return uniform() < p; }
  double normal() {  // Box–Muller
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
  Rng fork(std::uint64_t salt) { return Rng(next() ^ (salt * 0xd1342543de82ef95ull)); }

 private:
  std::uint64_t state_;
};

enum class Pattern : std::uint8_t { plain, paint, wood, planks, tiles, carpet, fabric, foliage, screen, keys, painting };

struct Material {
  Eigen::Vector3f albedo = Eigen::Vector3f::Constant(0.7f);  // sRGB in [0, 1]
  Pattern pattern = Pattern::plain;
  float grain = 0.04f;  // relative amplitude of the texture noise
  float scale = 0.05f;  // feature size of the texture noise, metres
};

// Palettes: a colour from a list, varied a little; materials of common kinds.
inline Eigen::Vector3f rgb(int r, int g, int b) { return Eigen::Vector3f(static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)) / 255.0f; }
template <std::size_t N>
Eigen::Vector3f pick(Rng& rng, const std::array<Eigen::Vector3f, N>& colours) {
  const Eigen::Vector3f c = colours[static_cast<std::size_t>(rng.index(static_cast<int>(N)))];
  return (c * static_cast<float>(rng.uniform(0.93, 1.05))).cwiseMin(1.0f);
}
Material wood(Rng& rng);
Material fabric(Rng& rng);
Material metal(Rng& rng);
Material plastic(Rng& rng);
Material plain(const Eigen::Vector3f& c, float grain = 0.03f, float scale = 0.03f);

// One solid of a model: its body and holes (object frame, material = the model's slot index).
struct ModelSolid {
  Primitive body;
  std::vector<Primitive> holes;
  bool thin = false;  // a thin part (leg, pole, spoke) that scans break or miss
};

struct Model {
  std::string name, category;
  std::vector<ModelSolid> solids;
  int slots = 1;  // material slots used by the primitives
  Eigen::AlignedBox3f bounds() const;
};

// Primitive helpers (object frame).
Eigen::Matrix3f rot_x(float a);
Eigen::Matrix3f rot_y(float a);
Eigen::Matrix3f rot_z(float a);
Primitive box(const Eigen::Vector3f& c, const Eigen::Vector3f& half, float round, int slot,
              const Eigen::Matrix3f& r = Eigen::Matrix3f::Identity());
Primitive cylinder(const Eigen::Vector3f& c, float radius, float half_height, float round, int slot,
                   const Eigen::Matrix3f& r = Eigen::Matrix3f::Identity());
Primitive cone(const Eigen::Vector3f& c, float r_bottom, float r_top, float half_height, int slot);
Primitive ellipsoid(const Eigen::Vector3f& c, const Eigen::Vector3f& radii, int slot,
                    const Eigen::Matrix3f& r = Eigen::Matrix3f::Identity());
Primitive capsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius, int slot);
Primitive torus(const Eigen::Vector3f& c, float major, float minor, int slot,
                const Eigen::Matrix3f& r = Eigen::Matrix3f::Identity());

// ---- the catalogue ----
// Names are "<category>/<variant>". Each function returns the same geometry for the same name.
Model make_chair(const std::string& variant);         // armless-a, armless-b, arms-a
Model make_office_chair(const std::string& variant);  // star-a, star-arms-a
Model make_table(const std::string& variant);         // rect-a, rect-b, round-a
Model make_desk(const std::string& variant);          // pedestal-a, frame-a
Model make_sofa(const std::string& variant);          // 2-seat-a, 3-seat-a
Model make_coffee_table(const std::string& variant);  // low-a
Model make_bookshelf(const std::string& variant);     // tall-a, wide-b
Model make_cabinet(const std::string& variant);       // 2-door-a, drawers-a
Model make_monitor(const std::string& variant);       // flat-a, flat-wide-b
Model make_keyboard();                                // keyboard/flat-a
Model make_cup(const std::string& variant);           // mug-a, mug-b
Model make_book(const std::string& variant);          // hardcover-a, paperback-b
Model make_lamp(const std::string& variant);          // floor-a, desk-a
Model make_plant(const std::string& variant);         // potted-a, potted-b, potted-c
Model make_box(const std::string& variant);           // cardboard-a, -b, -c
Model make_trash_can();                               // trash can/round-a
Model make_pillow();                                  // pillow/square-a
Model make_picture(const std::string& variant);       // picture/framed-a (landscape), framed-b
Model make_whiteboard();                              // whiteboard/wall-a

// Shelf compartments of a bookshelf model in its object frame: the free box above each board.
std::vector<Eigen::AlignedBox3f> bookshelf_compartments(const std::string& variant);

// ---- the room ----

struct PlacedInstance {
  std::string category, model;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // object → world
  Eigen::AlignedBox3d bounds;                              // world, of its primitives
};

struct Layout {
  SceneSdf sdf;
  std::vector<Material> materials;
  std::vector<PlacedInstance> instances;
  Eigen::AlignedBox3d room;     // interior: [0, W] × [0, D] × [0, H]
  double wall_thickness = 0.15;
  bool ceiling = false;
  double surface_area = 0.0;    // rough area estimate, for the first voxel size guess
};

// h_hint: a rough voxel size, so that walls are thick enough to mesh. back_faces: the walls' tops
// are meshed (no ceiling) rather than cut off above the room height.
Layout build_layout(std::uint64_t seed, double h_hint, bool ceiling, bool back_faces, double broken_thin_parts,
                    bool pushed_together = false);

}  // namespace sm::algo::scene
