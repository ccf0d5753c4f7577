// Colour-map pose refinement (spec/reconstruction.md REC-30 …): on generated frames with pose
// drift, the ground-truth regions projected through each frame's camera match the frame's true
// instance image better after refinement than before (OCE, paper §9, over pixels).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "algorithms/oce.hpp"
#include "algorithms/rasterize.hpp"
#include "ops/correspondences.hpp"
#include "ops/generate.hpp"
#include "ops/reconstruct.hpp"

using namespace sm;

namespace {

// Mean over frames of the OCE between the true instances projected through `poses` and the
// frames' instance images; background (either side) is not counted, nor pixels within 2 px of
// a true instance boundary (the pixel form of SEG-34's boundary tolerance: OCE weighs every
// sliver of a big neighbour heavily, and a resampled boundary is uncertain by a pixel anyway).
double projected_mask_oce(const ops::GeneratedScene& scene, const std::vector<ops::GeneratedFrame>& frames,
                          const std::vector<Eigen::Matrix4d>& poses) {
  const auto positions = scene.mesh->position_matrix();
  const auto faces = scene.mesh->face_matrix();
  double sum = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    model::Frame f;
    f.intrinsics = scene.intrinsics;
    f.camera_to_world = poses[i];
    algo::RasterOptions ro;
    ro.camera = ops::frame_camera(f);
    const auto raster = algo::rasterize(positions, faces, ro);
    const auto vertex = algo::vertex_at_pixels(raster, positions, faces, ro.camera);
    std::vector<std::int32_t> truth(vertex.size(), -1), projected(vertex.size(), -1);
    const int w = ro.camera.width, h = ro.camera.height;
    const auto& instance = frames[i].instance;
    const auto near_boundary = [&](int x, int y) {
      const auto here = instance[static_cast<std::size_t>(y) * w + x];
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int sx = std::clamp(x + dx, 0, w - 1), sy = std::clamp(y + dy, 0, h - 1);
          if (instance[static_cast<std::size_t>(sy) * w + sx] != here) return true;
        }
      return false;
    };
    for (std::size_t p = 0; p < vertex.size(); ++p) {
      if (instance[p] == 0 || vertex[p] < 0) continue;
      if (near_boundary(static_cast<int>(p % w), static_cast<int>(p / w))) continue;
      truth[p] = frames[i].instance[p] - 1;
      projected[p] = scene.scene.instance_of_vertex(vertex[p]);
    }
    sum += algo::oce(truth, projected).oce;
  }
  return sum / static_cast<double>(frames.size());
}

}  // namespace

TEST_CASE("REC-31: colour-map refinement reduces the projected-mask error that pose drift causes") {
  // With the mesh's colours as the anchor (a scanned mesh), and without (a fused one: the first
  // frame holds the world frame).
  const bool anchored = true;
  for (const bool with_colors : {anchored, !anchored}) {
  CAPTURE(with_colors);
  ops::GenerateRequest r;
  r.scene.seed = 2;
  r.scene.target_vertices = 80000;
  r.frames.count = 8;
  r.frames.width = 320;
  r.frames.height = 240;
  r.frames.pose_drift = 0.1;  // degrees a frame, random walk (and 2 mm)
  auto scene = ops::generate(r);
  REQUIRE(scene.has_value());
  std::vector<ops::GeneratedFrame> frames;
  REQUIRE(ops::render_frames(*scene, r.frames, [&](const ops::GeneratedFrame& f) -> Status {
            frames.push_back(f);
            return {};
          }).ok());
  std::vector<ops::ReconstructFrame> inputs;
  for (const auto& f : frames) {
    ops::ReconstructFrame in;
    in.frame.intrinsics = scene->intrinsics;
    in.frame.camera_to_world = f.recorded_pose;
    in.color_source = in.depth_source = "color/" + ops::frame_file_name(f.index);
    inputs.push_back(in);
  }
  const auto& truth = *scene->mesh;
  model::MeshData mesh;
  mesh.positions.assign(truth.positions().begin(), truth.positions().end());
  mesh.faces.assign(truth.faces().begin(), truth.faces().end());
  if (with_colors) mesh.colors.assign(truth.colors().begin(), truth.colors().end());
  ops::ReconstructOptions options;
  options.refine_poses = true;
  const ops::ColorLoader load = [&](std::size_t i) -> Result<algo::RgbImage> { return frames[i].color; };
  auto result = ops::colorize_mesh(mesh, inputs, load, options, {"test", 0, "Refine", ""});
  REQUIRE_MESSAGE(result.has_value(), (result.has_value() ? "" : result.error().what()));

  std::vector<Eigen::Matrix4d> recorded, refined, exact;
  for (const auto& f : frames) {
    recorded.push_back(f.recorded_pose);
    exact.push_back(f.true_pose);
  }
  for (const auto& f : result->history.current().frames()) {
    CHECK(model::is_rigid(f.camera_to_world));
    refined.push_back(f.camera_to_world);
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto angle = [&](const Eigen::Matrix4d& a) {
      const Eigen::Matrix3d d = a.topLeftCorner<3, 3>().transpose() * exact[i].topLeftCorner<3, 3>();
      return std::acos(std::clamp((d.trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
    };
    MESSAGE("frame ", i, ": rotation error recorded ", angle(recorded[i]), " refined ", angle(refined[i]), ", offset recorded ",
            (recorded[i].col(3) - exact[i].col(3)).norm(), " refined ", (refined[i].col(3) - exact[i].col(3)).norm());
  }
  const double before = projected_mask_oce(*scene, frames, recorded);
  const double after = projected_mask_oce(*scene, frames, refined);
  const double floor = projected_mask_oce(*scene, frames, exact);
  MESSAGE("projected-mask OCE: exact poses ", floor, ", drifted ", before, ", refined ", after,
          "; photometric cost ", result->stats.refine_initial_cost, " -> ", result->stats.refine_final_cost);
  CHECK(result->stats.refine_final_cost < result->stats.refine_initial_cost);
  CHECK(before > floor + 0.02);  // the drift does misalign the masks
  CHECK(after < before - 0.5 * (before - floor));  // refinement removes at least half the excess
  }
}
