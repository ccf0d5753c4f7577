// The synthetic scene command (spec/generator.md): documents, frames and ground truth agree.
#include <doctest/doctest.h>

#include <set>

#include "algorithms/rasterize.hpp"
#include "ops/generate.hpp"

using namespace sm;

namespace {

ops::GenerateRequest small_request(std::uint64_t seed, std::size_t frames = 12) {
  ops::GenerateRequest r;
  r.scene.seed = seed;
  r.scene.target_vertices = 40000;
  r.frames.count = frames;
  r.frames.width = 160;
  r.frames.height = 120;
  return r;
}

std::vector<ops::GeneratedFrame> frames_of(const ops::GeneratedScene& scene, const ops::FrameOptions& options) {
  std::vector<ops::GeneratedFrame> out;
  REQUIRE(ops::render_frames(scene, options, [&](const ops::GeneratedFrame& f) -> Status {
            out.push_back(f);
            return {};
          }).ok());
  return out;
}

}  // namespace

TEST_CASE("GEN-1: the ground-truth document has one labelled region per instance, in the instance's category") {
  const auto request = small_request(5);
  auto scene = ops::generate(request);
  REQUIRE(scene);
  const auto gt = ops::ground_truth_document(*scene, request);
  const auto& doc = gt.current();
  REQUIRE(doc.check_invariants().ok());
  CHECK(doc.region_count() == scene->scene.instances.size());
  for (std::size_t v = 0; v < doc.mesh().vertex_count(); v += 97) {
    const auto instance = scene->scene.instance_of_vertex(static_cast<Eigen::Index>(v));
    const auto* region = doc.region(doc.region_of_vertex(static_cast<model::VertexIndex>(v)));
    REQUIRE(region);
    CHECK(doc.label(region->annotation.label)->name == scene->scene.instances[static_cast<std::size_t>(instance)].category);
  }
  for (const auto& [id, label] : doc.labels()) {
    CAPTURE(label.name);
    CHECK(label.nyu40_id.has_value());  // every generated category maps through the ScanNet TSV
    CHECK(label.scannet_id.has_value());
  }
  CHECK(gt.current().frames().size() == request.frames.count);
}

TEST_CASE("GEN-2: ground-truth masks equal the rendering of the per-vertex ground truth") {
  const auto request = small_request(6, 6);
  auto scene = ops::generate(request);
  REQUIRE(scene);
  const auto gt = ops::ground_truth_document(*scene, request);
  const auto& doc = gt.current();
  const auto frames = frames_of(*scene, request.frames);
  const auto positions = doc.mesh().position_matrix();
  const auto faces = doc.mesh().face_matrix();
  for (const auto& f : frames) {
    const model::Frame& frame = doc.frames()[f.index];
    algo::RasterOptions o;
    o.camera = {frame.intrinsics.fx, frame.intrinsics.fy, frame.intrinsics.cx, frame.intrinsics.cy,
                static_cast<int>(frame.intrinsics.width), static_cast<int>(frame.intrinsics.height),
                frame.camera_to_world.inverse()};
    o.far = 20;
    const auto raster = algo::rasterize(positions, faces, o);
    const auto vertex = algo::vertex_at_pixels(raster, positions, faces, o.camera);
    std::size_t differing = 0;
    for (std::size_t p = 0; p < vertex.size(); ++p) {
      const std::uint16_t expected =
          vertex[p] < 0 ? 0 : static_cast<std::uint16_t>(doc.segmentation()->supervertex_of(static_cast<model::VertexIndex>(vertex[p])) + 1);
      if (expected != f.instance[p]) ++differing;
    }
    CHECK(differing == 0);
  }
}

TEST_CASE("GEN-3: every instance is visible in at least one frame") {
  for (std::uint64_t seed : {1, 2, 3}) {
    CAPTURE(seed);
    auto request = small_request(seed, 30);
    auto scene = ops::generate(request);
    REQUIRE(scene);
    std::set<std::uint16_t> seen;
    for (const auto& f : frames_of(*scene, request.frames)) seen.insert(f.instance.begin(), f.instance.end());
    for (const auto& instance : scene->scene.instances) {
      CAPTURE(instance.model);
      CHECK(seen.contains(static_cast<std::uint16_t>(instance.id + 1)));
    }
  }
}

TEST_CASE("GEN-4: depth agrees with geometry: every depth pixel back-projects onto the surface it shows") {
  auto request = small_request(7, 4);
  auto scene = ops::generate(request);
  REQUIRE(scene);
  const auto positions = scene->mesh->position_matrix();
  const auto faces = scene->mesh->face_matrix();
  const auto& k = scene->intrinsics;
  const double tolerance = 2.5 * scene->scene.voxel_size + 0.001;  // one mesh edge plus millimetre rounding
  for (const auto& f : frames_of(*scene, request.frames)) {
    algo::RasterOptions o;
    o.camera = {k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), f.true_pose.inverse()};
    o.far = 20;
    const auto raster = algo::rasterize(positions, faces, o);
    const auto vertex = algo::vertex_at_pixels(raster, positions, faces, o.camera);
    std::size_t checked = 0;
    for (int y = 0; y < static_cast<int>(k.height); y += 2)
      for (int x = 0; x < static_cast<int>(k.width); x += 2) {
        const std::size_t p = static_cast<std::size_t>(y) * k.width + x;
        if (f.depth_mm[p] == 0) continue;
        const double z = f.depth_mm[p] / 1000.0;
        const Eigen::Vector4d camera_point((x - k.cx) / k.fx * z, (y - k.cy) / k.fy * z, z, 1);
        const Eigen::Vector3d world = (f.true_pose * camera_point).head<3>();
        const Eigen::Vector3d nearest = positions.row(vertex[p]).transpose().cast<double>();
        CHECK((world - nearest).norm() < tolerance);
        ++checked;
      }
    CHECK(checked > 1000);
  }
}

TEST_CASE("GEN-5: the same seed gives the same scene and frames, another seed another scene") {
  const auto a = ops::generate(small_request(9, 2)), b = ops::generate(small_request(9, 2)), c = ops::generate(small_request(10, 2));
  REQUIRE(a);
  REQUIRE(b);
  REQUIRE(c);
  CHECK(a->mesh->content_hash() == b->mesh->content_hash());
  CHECK(a->mesh->content_hash() != c->mesh->content_hash());
  const auto fa = frames_of(*a, small_request(9, 2).frames), fb = frames_of(*b, small_request(9, 2).frames);
  CHECK(fa[1].color.pixels == fb[1].color.pixels);
  CHECK(fa[1].depth_mm == fb[1].depth_mm);
}

TEST_CASE("GEN-6: sensor defects: noisy depth, drifting recorded poses, colour shifted against depth") {
  auto request = small_request(11, 8);
  request.frames.depth_noise = 1.0;
  request.frames.pose_drift = 0.1;
  request.frames.misregistration = 3.0;
  auto scene = ops::generate(request);
  REQUIRE(scene);
  CHECK_FALSE(scene->recorded_poses.back().isApprox(scene->true_poses.back(), 1e-6));
  auto clean_request = small_request(11, 8);
  auto clean = ops::generate(clean_request);
  const auto noisy = frames_of(*scene, request.frames), exact = frames_of(*clean, clean_request.frames);
  CHECK(noisy[3].depth_mm != exact[3].depth_mm);
  CHECK(noisy[3].color.pixels != exact[3].color.pixels);
  // Ground truth labels the colour image (from the true pose): shifted with it, not drifted.
  CHECK(noisy[3].instance != exact[3].instance);
  auto drift_only = small_request(11, 8);
  drift_only.frames.pose_drift = 0.1;
  auto drifted = ops::generate(drift_only);
  REQUIRE(drifted);
  CHECK(frames_of(*drifted, drift_only.frames)[3].instance == exact[3].instance);
}

TEST_CASE("GEN-7: bad generator options are refused with a message") {
  auto r = small_request(1);
  r.scene.target_vertices = 10;
  CHECK_FALSE(ops::generate(r));
  r = small_request(1);
  r.frames.width = 3;
  auto e = ops::generate(r);
  REQUIRE_FALSE(e);
  CHECK(e.error().message.find("frame size") != std::string::npos);
}
