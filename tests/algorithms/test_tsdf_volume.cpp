// TSDF fusion over sparse voxel blocks and median vertex colours (spec/reconstruction.md).
#include <doctest/doctest.h>

#include <cmath>

#include "algorithms/median_vertex_colors.hpp"
#include "algorithms/tsdf_volume.hpp"

using namespace sm;

namespace {

algo::Camera small_camera() {
  algo::Camera c;
  c.fx = c.fy = 100;
  c.cx = 79.5;
  c.cy = 59.5;
  c.width = 160;
  c.height = 120;
  return c;
}

// A fronto-parallel wall at camera depth `z`, seen from the identity pose.
algo::TsdfVolume wall_volume(double z, int threads) {
  algo::TsdfOptions o;
  o.voxel_size = 0.02;
  o.truncation = 0.08;
  o.threads = threads;
  algo::TsdfVolume volume(o);
  const auto camera = small_camera();
  std::vector<float> depth(static_cast<std::size_t>(camera.width) * camera.height, static_cast<float>(z));
  for (int i = 0; i < 3; ++i) volume.integrate({camera.width, camera.height, depth}, camera);
  return volume;
}

}  // namespace

TEST_CASE("REC-1: fusing a flat wall gives a mesh on the wall, facing the camera") {
  const auto volume = wall_volume(1.013, 0);
  const auto mesh = volume.extract_mesh();
  REQUIRE(mesh.faces.rows() > 100);
  for (Eigen::Index v = 0; v < mesh.positions.rows(); ++v) CHECK(std::abs(mesh.positions(v, 2) - 1.013f) < 0.002f);
  // Triangles face increasing distance values, i.e. free space, i.e. the camera at z = 0.
  const Eigen::Vector3f a = mesh.positions.row(mesh.faces(0, 0)), b = mesh.positions.row(mesh.faces(0, 1)),
                        c = mesh.positions.row(mesh.faces(0, 2));
  CHECK((b - a).cross(c - a).z() < 0);
}

TEST_CASE("REC-2: only blocks within the truncation band of an observed depth exist") {
  const auto volume = wall_volume(1.0, 0);
  // 8-voxel blocks at 2 cm: the band [0.92, 1.08] m spans at most 2–3 blocks in depth.
  const double block = 8 * 0.02;
  for (int z = -10; z < 40; ++z) {
    const double lo = z * block - 0.01, hi = (z + 1) * block - 0.01;  // the block's voxel centres, ± half a voxel
    const bool in_band = hi >= 1.0 - 0.08 - 0.02 && lo <= 1.0 + 0.08 + 0.02;
    if (!in_band) CHECK(volume.voxel({0, 0, z * 8}).second == 0.0f);
  }
  CHECK(volume.voxel({0, 0, 50}).second > 0.0f);  // the voxel on the wall, at z = 1.0 m
  // The view is about 12 × 10 blocks wide at 1 m and the band two blocks deep; a dense volume
  // over the frustum out to the wall would hold seven layers.
  CHECK(volume.block_count() <= 2 * 13 * 11);
}

TEST_CASE("REC-3: the fused mesh does not depend on the thread count") {
  const auto one = wall_volume(1.007, 1).extract_mesh();
  const auto two = wall_volume(1.007, 2).extract_mesh();
  CHECK(one.positions == two.positions);
  CHECK(one.faces == two.faces);
}

TEST_CASE("REC-4: options are validated: voxel size, truncation at least one voxel, depth range") {
  algo::TsdfOptions o;
  CHECK(o.validate().empty());
  o.voxel_size = 0;
  CHECK(!o.validate().empty());
  o = {};
  o.truncation = o.voxel_size / 2;
  CHECK(!o.validate().empty());
  o = {};
  o.max_depth = o.min_depth;
  CHECK(!o.validate().empty());
  o = {};
  o.voxel_size = std::nan("");
  CHECK(!o.validate().empty());
  CHECK_THROWS_AS(algo::TsdfVolume{o}, std::invalid_argument);
}

TEST_CASE("REC-5: a vertex's colour is the per-channel median over the frames that see it") {
  // One big triangle at z = 1 and a probe vertex on it; three uniform frames, one an outlier.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> probe(4, 3);
  probe << -5, -5, 1, 0, 5, 1, 5, -5, 1, 0, 0, 1;  // one more vertex, not in any face
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> probe_faces(1, 3);
  probe_faces << 0, 1, 2;
  algo::MedianVertexColors colors(probe, probe_faces, {});
  const auto camera = small_camera();
  colors.add_frame(algo::RgbImage(camera.width, camera.height, {10, 200, 30}), camera);
  colors.add_frame(algo::RgbImage(camera.width, camera.height, {12, 190, 30}), camera);
  colors.add_frame(algo::RgbImage(camera.width, camera.height, {255, 0, 255}), camera);
  const auto out = colors.finish();
  // Vertices 0–2 project outside the 160×120 image; vertex 3 at the centre is seen thrice.
  CHECK(out[3] == std::array<std::uint8_t, 3>{12, 190, 30});
  CHECK(out[0] == algo::MedianColorOptions{}.unseen);
  CHECK(colors.unseen_vertices() == 3);
}

TEST_CASE("REC-5: a vertex hidden behind another surface takes no colour from that frame") {
  // Two triangles: a near one covering the image centre, a far one behind it.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> positions(7, 3);
  positions << -1, -1, 1, 0, 1, 1, 1, -1, 1,   // near, z = 1
      -5, -5, 2, 0, 5, 2, 5, -5, 2,             // far, z = 2
      0, 0, 2;                                  // a far point straight behind the near triangle
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> faces(2, 3);
  faces << 0, 1, 2, 3, 4, 5;
  algo::MedianVertexColors colors(positions, faces, {});
  const auto camera = small_camera();
  colors.add_frame(algo::RgbImage(camera.width, camera.height, {1, 2, 3}), camera);
  const auto out = colors.finish();
  CHECK(out[6] == algo::MedianColorOptions{}.unseen);
}
