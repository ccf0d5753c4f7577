#pragma once
// Synthetic reconstructed indoor scenes, ScanNet/SceneNN-like, for tests, benchmarks and demos:
// a furnished room built as a signed distance field (rounded boxes, cylinders, cones,
// ellipsoids, capsules, tori; door and window holes cut out of the walls), meshed by marching
// cubes at the voxel size that yields the requested vertex count, with per-vertex instances and
// colours, and the defects of real scans (noise, holes, missing back faces, broken thin parts).
//
// Coordinates: metres, right-handed, z up, floor at z = 0, room interior [0, W] × [0, D] × [0, H].
// Deterministic: the same options give the same arrays, whatever the thread count.
// spec/generator.md ("Geometry") is the normative description.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sm::algo {

struct SceneOptions {
  std::uint64_t seed = 1;
  std::size_t target_vertices = 200'000;  // 10,000 .. 3,500,000; the result is within 5 %
  bool ceiling = false;
  double position_noise = 0.0;      // σ (metres) of Gaussian noise on each coordinate, after meshing; ≤ 0.05
  double hole_fraction = 0.0;       // fraction of the surface removed as scan holes (small patches); ≤ 0.5
  bool missing_back_faces = true;   // no surface outside the walls or under the floor, as scanned from inside
  double broken_thin_parts = 0.0;   // probability that a thin part (leg, pole, handle) is cut short or missing
  // Furniture pushed together as people leave it (GEO-3b): chairs pushed in at a table until their
  // back presses into its top's edge, so that the scan's surface joins them into one piece.
  bool pushed_together = false;

  // Empty when usable, otherwise what is wrong.
  std::string validate() const;
};

struct SceneInstance {
  std::int32_t id = 0;   // its index in SceneResult::instances and its value in instance_of_vertex
  std::string category;  // a ScanNet v2 raw_category (scannetv2-labels.combined.tsv)
  std::string model;     // "chair/armless-a": the same name means the same geometry in the object frame;
                         // "room/…" and "books/row-…" parts are unique to their scene
  Eigen::Isometry3d object_to_world = Eigen::Isometry3d::Identity();  // rotation about z + translation
  Eigen::AlignedBox3d world_bounds;  // of its primitives (before defects)
  std::size_t vertex_count = 0;
};

struct SceneResult {
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> positions;      // #V by 3, metres
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> faces;  // #F by 3, counter-clockwise seen from outside
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor> colors;  // #V by 3, sRGB
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, 1> instance_of_vertex;       // #V, index into instances
  std::vector<SceneInstance> instances;  // each has at least one vertex
  Eigen::AlignedBox3d room_bounds;       // the interior: [0, W] × [0, D] × [0, H]
  double voxel_size = 0.0;               // marching-cubes lattice spacing used (metres)
  double wall_thickness = 0.0;
  int meshing_passes = 0;                // full-resolution passes needed to land within tolerance
  double removed_surface_fraction = 0.0; // area fraction removed as holes
};

// Throws std::invalid_argument when options.validate() is not empty (a caller's bug).
SceneResult generate_scene(const SceneOptions& options);

// Every category the generator can emit, sorted.
std::span<const std::string_view> scene_categories();

}  // namespace sm::algo
