#include <doctest/doctest.h>

#include <Eigen/LU>

#include <fstream>

#include "algorithms/camera_path.hpp"
#include "format/trajectory.hpp"
#include "tests/support/shared_data.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

TEST_CASE("TRAJ-1: trajectory.log round-trips camera poses exactly") {
  testing::TempDir dir;
  algo::CameraPathOptions o;
  o.frames = 25;
  const auto poses = algo::camera_path(o);
  REQUIRE(format::write_trajectory_log(dir.path() / "trajectory.log", poses).ok());
  auto back = format::read_trajectory_log(dir.path() / "trajectory.log");
  REQUIRE(back);
  REQUIRE(back->size() == poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) CHECK((*back)[i] == poses[i]);
}

TEST_CASE("TRAJ-2: a malformed trajectory.log names the line") {
  testing::TempDir dir;
  const auto path = dir.path() / "bad.log";
  {
    std::ofstream(path) << "0 0 1\n1 0 0 0\n0 1 0 0\n0 0 x 0\n0 0 0 1\n";
  }
  auto r = format::read_trajectory_log(path);
  REQUIRE_FALSE(r);
  CHECK(r.error().context.find("line 4") != std::string::npos);
  {
    std::ofstream(path) << "0 0 1\n1 0 0 0\n";
  }
  CHECK_FALSE(format::read_trajectory_log(path));
}

TEST_CASE("TRAJ-3: the Redwood sample trajectory reads (when the shared data is present)") {
  const std::filesystem::path path = sm::testing::shared_data_dir() / "rgbd/livingroom1-synthetic/trajectory.log";
  if (!std::filesystem::exists(path)) return;
  auto r = format::read_trajectory_log(path);
  REQUIRE(r);
  CHECK(r->size() == 5);
  CHECK((*r)[0](3, 3) == 1.0);
}

TEST_CASE("PATH-1: the camera path stays inside the room at eye height, with rigid poses") {
  algo::CameraPathOptions o;
  o.frames = 40;
  const auto poses = algo::camera_path(o);
  REQUIRE(poses.size() == 40);
  for (const auto& p : poses) {
    const Eigen::Matrix3d r = p.topLeftCorner<3, 3>();
    CHECK((r.transpose() * r).isIdentity(1e-9));
    CHECK(r.determinant() == doctest::Approx(1.0));
    const Eigen::Vector3d eye = p.topRightCorner<3, 1>();
    CHECK((eye.array() > o.room_min.array()).all());
    CHECK((eye.array() < o.room_max.array()).all());
    CHECK(eye.z() == doctest::Approx(o.eye_height).epsilon(0.1));
  }
  CHECK(algo::camera_path(o) == poses);  // deterministic
  const auto drift = algo::drifted(poses, 0.05, 0.002, 3);
  CHECK(drift.size() == poses.size());
  CHECK(!(drift.back() - poses.back()).isZero(1e-9));
}
