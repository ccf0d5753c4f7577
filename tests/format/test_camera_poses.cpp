// Camera trajectories and intrinsics in the datasets' forms (spec/interop.md, IO-50 …).
#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <fstream>

#include "format/camera_poses.hpp"
#include "format/trajectory.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/shared_data.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {
void write(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST_CASE("IO-50: TUM lines are timestamp tx ty tz qx qy qz qw, the quaternion in x y z w order") {
  testing::TempDir dir;
  const double s = std::sqrt(0.5);
  write(dir.path() / "groundtruth.txt", "# timestamp tx ty tz qx qy qz qw\n1305031102.175304 1 2 3 0 0 " + std::to_string(s) + " " +
                                            std::to_string(s) + "\n\n1305031102.211214 0 0 0 0 0 0 2\n");
  auto t = format::read_trajectory(dir.path() / "groundtruth.txt", format::TrajectoryFormat::tum);
  REQUIRE_MESSAGE(t, testing::error_text(t));
  REQUIRE(t->frames.size() == 2);
  const auto& m = t->frames[0].camera_to_world;
  // 90° about z: the camera's x axis points along world y.
  CHECK((m.topLeftCorner<3, 3>() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-6));
  CHECK(m.topRightCorner<3, 1>().isApprox(Eigen::Vector3d(1, 2, 3)));
  CHECK(t->frames[0].timestamp == doctest::Approx(1305031102.175304));
  CHECK(t->frames[1].camera_to_world.isApprox(Eigen::Matrix4d::Identity()));  // normalised quaternion
  CHECK(t->frames[1].index == 1);
}

TEST_CASE("IO-51: plain lists are tx ty tz qx qy qz qw, a malformed line is an error naming it") {
  testing::TempDir dir;
  write(dir.path() / "pose.txt", "0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n1 0 0 0 0 0\n");
  auto t = format::read_trajectory(dir.path() / "pose.txt", format::TrajectoryFormat::plain);
  REQUIRE_FALSE(t);
  CHECK(t.error().what().find("pose.txt: line 3") != std::string::npos);
  write(dir.path() / "pose.txt", "0 0 0 0 0 0 0\n");
  t = format::read_trajectory(dir.path() / "pose.txt", format::TrajectoryFormat::plain);
  REQUIRE_FALSE(t);
  CHECK(t.error().what().find("quaternion") != std::string::npos);
}

TEST_CASE("IO-52: ScanNet pose files are read in frame order, and -inf poses (tracking lost) are skipped and reported") {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.path() / "pose");
  const std::string identity = "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  write(dir.path() / "pose" / "10.txt", "1 0 0 5\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  write(dir.path() / "pose" / "2.txt", identity);
  write(dir.path() / "pose" / "3.txt", "-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n");
  auto t = format::read_trajectory(dir.path(), format::TrajectoryFormat::scannet);
  REQUIRE_MESSAGE(t, testing::error_text(t));
  REQUIRE(t->frames.size() == 2);
  CHECK(t->frames[0].index == 2);
  CHECK(t->frames[1].index == 10);
  CHECK(t->frames[1].camera_to_world(0, 3) == 5);
  REQUIRE(t->warnings.size() == 1);
  CHECK(t->warnings[0].find("3.txt") != std::string::npos);
  write(dir.path() / "pose" / "4.txt", "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  auto scaled = format::read_trajectory(dir.path() / "pose", format::TrajectoryFormat::scannet);
  REQUIRE_FALSE(scaled);
  CHECK(scaled.error().what().find("4.txt") != std::string::npos);
}

TEST_CASE("IO-53: intrinsics come from each file form, flags override them, and missing values are named") {
  testing::TempDir dir;
  write(dir.path() / "intrinsics.txt", "# fx fy cx cy width height\n525 526 319.5 239.5 640 480\n");
  auto k = format::read_intrinsics(dir.path() / "intrinsics.txt", {});
  REQUIRE_MESSAGE(k, testing::error_text(k));
  CHECK(*k == model::Intrinsics{525, 526, 319.5, 239.5, 640, 480});

  write(dir.path() / "intrinsic_color.txt", "1170.187988 0 647.75 0\n0 1170.187988 483.75 0\n0 0 1 0\n0 0 0 1\n");
  auto no_size = format::read_intrinsics(dir.path() / "intrinsic_color.txt", {});
  REQUIRE_FALSE(no_size);
  CHECK(no_size.error().what().find("width, height") != std::string::npos);
  format::IntrinsicsOverrides size;
  size.width = 1296;
  size.height = 968;
  size.fx = 1000;
  auto matrix = format::read_intrinsics(dir.path() / "intrinsic_color.txt", size);
  REQUIRE(matrix);
  CHECK(*matrix == model::Intrinsics{1000, 1170.187988, 647.75, 483.75, 1296, 968});

  format::IntrinsicsOverrides flags{525, 525, 320, 240, 640, 480};
  CHECK(format::read_intrinsics(std::nullopt, flags));
  flags.fx = -1;
  CHECK_FALSE(format::read_intrinsics(std::nullopt, flags));
  write(dir.path() / "bad.txt", "1 2 3\n");
  CHECK_FALSE(format::read_intrinsics(dir.path() / "bad.txt", {}));
}

TEST_CASE("IO-53: the real datasets' trajectories and intrinsics read (skipped without ../shared/data)") {
  const auto data = testing::shared_data_dir();
  const auto scan_txt = data / "scannet" / "scene0000_00" / "scene0000_00.txt";
  const auto open3d = data / "rgbd" / "livingroom1-synthetic" / "camera_primesense.json";
  const auto pose_txt = data / "rgbd" / "kinect-5-frames" / "pose.txt";
  const auto log = data / "rgbd" / "livingroom1-synthetic" / "trajectory.log";
  if (!std::filesystem::exists(scan_txt) || !std::filesystem::exists(open3d) || !std::filesystem::exists(pose_txt)) {
    MESSAGE("skipped: ../shared/data is absent");
    return;
  }
  auto scannet = format::read_intrinsics(scan_txt, {});
  REQUIRE_MESSAGE(scannet, testing::error_text(scannet));
  CHECK(*scannet == model::Intrinsics{1170.187988, 1170.187988, 647.75, 483.75, 1296, 968});
  auto primesense = format::read_intrinsics(open3d, {});
  REQUIRE_MESSAGE(primesense, testing::error_text(primesense));
  CHECK(*primesense == model::Intrinsics{525, 525, 319.5, 239.5, 640, 480});
  auto plain = format::read_trajectory(pose_txt, format::TrajectoryFormat::plain);
  REQUIRE_MESSAGE(plain, testing::error_text(plain));
  CHECK(plain->frames.size() == 5);
  auto redwood = format::read_trajectory(log, format::TrajectoryFormat::redwood);
  REQUIRE_MESSAGE(redwood, testing::error_text(redwood));
  CHECK(redwood->frames.size() == 5);
}
