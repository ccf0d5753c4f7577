// RGB-D sequences on disk: pairing images with poses, and the real five-frame sequences of
// ../shared/data/rgbd (spec/reconstruction.md; skipped when the data is absent).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "algorithms/rasterize.hpp"
#include "format/camera_poses.hpp"
#include "format/rgbd_frames.hpp"
#include "format/rgbd_sequence.hpp"
#include "ops/reconstruct.hpp"
#include "tests/support/shared_data.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "";
}

format::Trajectory poses(std::size_t n) {
  format::Trajectory t;
  for (std::size_t i = 0; i < n; ++i) t.frames.push_back({Eigen::Matrix4d::Identity(), 0.0, i});
  return t;
}

// Reconstructs a real sequence at 2 cm and checks that it is a plausible piece of a room.
void check_real_sequence(const fs::path& dir, const fs::path& trajectory_file, format::TrajectoryFormat format,
                         const model::Intrinsics& intrinsics, double depth_scale, double max_unseen) {
  auto trajectory = format::read_trajectory(trajectory_file, format);
  REQUIRE_MESSAGE(trajectory.has_value(), (trajectory.has_value() ? "" : trajectory.error().what()));
  auto paths = format::pair_rgbd_frames(dir, *trajectory, format);
  REQUIRE_MESSAGE(paths.has_value(), (paths.has_value() ? "" : paths.error().what()));
  REQUIRE(paths->size() == 5);
  std::vector<ops::ReconstructFrame> frames;
  for (const auto& p : *paths) {
    ops::ReconstructFrame f;
    f.frame.intrinsics = intrinsics;
    f.frame.camera_to_world = p.pose.camera_to_world;
    // Image paths relative to the sequence's folder, as reconstruct records them (IO-56).
    f.frame.color_image = format::path_relative_to(p.color, dir);
    f.frame.depth_image = format::path_relative_to(p.depth, dir);
    f.color_source = p.color.string();
    f.depth_source = p.depth.string();
    frames.push_back(f);
  }
  ops::ReconstructOptions options;
  options.tsdf.voxel_size = 0.02;
  options.tsdf.truncation = 0.08;
  options.depth_scale = depth_scale;
  const auto load = [&](std::size_t i) { return format::read_rgbd_images((*paths)[i].color, (*paths)[i].depth); };
  auto result = ops::reconstruct(frames, load, options, {"test", 0, "Reconstruct", ""});
  REQUIRE_MESSAGE(result.has_value(), (result.has_value() ? "" : result.error().what()));
  const auto& mesh = result->history.current().mesh();
  MESSAGE(dir.filename().string(), ": ", mesh.vertex_count(), " vertices, ", result->stats.blocks, " blocks");
  CHECK(mesh.vertex_count() > 5000);
  MESSAGE("unseen vertices ", result->stats.unseen_vertices);
  CHECK(static_cast<double>(result->stats.unseen_vertices) < max_unseen * static_cast<double>(mesh.vertex_count()));
  Eigen::AlignedBox3f box;
  for (const auto& p : mesh.positions()) box.extend(p);
  const float diagonal = box.diagonal().norm();
  MESSAGE("bounding box diagonal ", diagonal, " m");
  CHECK(diagonal > 1.0f);   // a room's worth, not a speck …
  CHECK(diagonal < 12.0f);  // … nor a smear of misplaced frames

  // The mesh explains the first frame's depth: rendered from its pose, it agrees with the
  // measurement to within a voxel at the median pixel.
  auto first = load(0);
  REQUIRE(first.has_value());
  algo::RasterOptions ro;
  ro.camera = {intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy, static_cast<int>(intrinsics.width),
               static_cast<int>(intrinsics.height), frames[0].frame.camera_to_world.inverse()};
  const auto raster = algo::rasterize(mesh.position_matrix(), mesh.face_matrix(), ro);
  std::vector<double> diff;
  for (std::size_t p = 0; p < raster.depth.size(); ++p) {
    const double measured = first->depth[p] / depth_scale;
    if (raster.face[p] >= 0 && measured > 0.1 && measured < options.tsdf.max_depth)
      diff.push_back(std::abs(raster.depth[p] - measured));
  }
  REQUIRE(diff.size() > raster.depth.size() / 4);  // the mesh covers most of the view
  std::nth_element(diff.begin(), diff.begin() + static_cast<std::ptrdiff_t>(diff.size() / 2), diff.end());
  MESSAGE("median |rendered − measured depth| ", diff[diff.size() / 2], " m");
  CHECK(diff[diff.size() / 2] < options.tsdf.voxel_size);
}

}  // namespace

TEST_CASE("REC-11: images pair with poses in the order of the numbers in their names") {
  testing::TempDir dir;
  for (const char* n : {"10", "2", "1"}) {
    touch(dir.path() / "color" / (std::string(n) + ".png"));
    touch(dir.path() / "depth" / (std::string(n) + ".pgm"));
  }
  touch(dir.path() / "depth" / "notes.txt");  // not an image: ignored
  auto paths = format::pair_rgbd_frames(dir.path(), poses(3), format::TrajectoryFormat::plain);
  REQUIRE(paths.has_value());
  CHECK((*paths)[0].color.filename() == "1.png");
  CHECK((*paths)[1].depth.filename() == "2.pgm");
  CHECK((*paths)[2].color.filename() == "10.png");
}

TEST_CASE("REC-11: a missing frame or folder is an error naming the folder") {
  testing::TempDir dir;
  for (const char* n : {"0", "1", "2"}) touch(dir.path() / "color" / (std::string(n) + ".png"));
  for (const char* n : {"0", "2"}) touch(dir.path() / "depth" / (std::string(n) + ".png"));
  auto paths = format::pair_rgbd_frames(dir.path(), poses(3), format::TrajectoryFormat::redwood);
  REQUIRE(!paths.has_value());
  CHECK(paths.error().what().find((dir.path() / "depth").string()) != std::string::npos);
  // ScanNet matches by number: frame 1 has no depth image.
  paths = format::pair_rgbd_frames(dir.path(), poses(3), format::TrajectoryFormat::scannet);
  REQUIRE(!paths.has_value());
  CHECK(paths.error().what().find("frame 1") != std::string::npos);
  paths = format::pair_rgbd_frames(dir.path() / "nowhere", poses(3), format::TrajectoryFormat::redwood);
  REQUIRE(!paths.has_value());
  CHECK(paths.error().what().find("nowhere") != std::string::npos);
}

TEST_CASE("REC-11: an unreadable image is an error naming it") {
  testing::TempDir dir;
  touch(dir.path() / "color" / "0.png");
  touch(dir.path() / "depth" / "0.png");
  auto images = format::read_rgbd_images(dir.path() / "color" / "0.png", dir.path() / "depth" / "0.png");
  REQUIRE(!images.has_value());
  CHECK(images.error().what().find("0.png") != std::string::npos);
}

TEST_CASE("REC-12: the real rendered living-room sequence reconstructs a plausible partial room") {
  const auto dir = testing::shared_data_dir() / "rgbd" / "livingroom1-synthetic";
  if (!fs::exists(dir / "trajectory.log")) {
    MESSAGE("skipped: ", dir.string(), " is absent");
    return;
  }
  auto intrinsics = format::read_intrinsics(dir / "camera_primesense.json", {});
  REQUIRE(intrinsics.has_value());
  check_real_sequence(dir, dir / "trajectory.log", format::TrajectoryFormat::redwood, *intrinsics, 1000.0, 0.05);
}

TEST_CASE("REC-12: the real Kinect five-frame sequence (PGM depth, pose list) reconstructs a plausible partial room") {
  const auto dir = testing::shared_data_dir() / "rgbd" / "kinect-5-frames";
  if (!fs::exists(dir / "pose.txt")) {
    MESSAGE("skipped: ", dir.string(), " is absent");
    return;
  }
  model::Intrinsics k{518.0, 519.0, 325.5, 253.5, 640, 480};
  // Real sensor noise: about a tenth of the vertices (ragged fragments at depth edges) fail the
  // visibility depth test in every frame and stay grey.
  check_real_sequence(dir, dir / "pose.txt", format::TrajectoryFormat::plain, k, 1000.0, 0.15);
}
