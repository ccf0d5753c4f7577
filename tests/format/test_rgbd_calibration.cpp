// Colour and depth cameras of different sizes from ScanNet's calibration files
// (spec/reconstruction.md REC-14).
#include <doctest/doctest.h>

#include <fstream>

#include "format/rgbd_calibration.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

const char* kInfo =
    "m_versionNumber = 4\n"
    "m_sensorName = StructureSensor\n"
    "m_colorWidth = 1296\n"
    "m_colorHeight = 968\n"
    "m_depthWidth = 640\n"
    "m_depthHeight = 480\n"
    "m_depthShift = 1000\n"
    "m_calibrationColorIntrinsic = 1169.62 0 646.295 0 0 1167.11 489.927 0 0 0 1 0 0 0 0 1 \n"
    "m_calibrationColorExtrinsic = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 \n"
    "m_calibrationDepthIntrinsic = 571.623 0 319.5 0 0 571.623 239.5 0 0 0 1 0 0 0 0 1 \n"
    "m_calibrationDepthExtrinsic = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 \n"
    "m_frames.size = 5578\n";

}  // namespace

TEST_CASE("REC-14: ScanNet's _info.txt gives both cameras, the depth shift and an identity colour-to-depth") {
  testing::TempDir dir;
  auto c = format::read_rgbd_calibration(write(dir.path() / "scene0000_00_info.txt", kInfo));
  REQUIRE_MESSAGE(c.has_value(), (c.has_value() ? "" : c.error().what()));
  CHECK(c->color == model::Intrinsics{1169.62, 1167.11, 646.295, 489.927, 1296, 968});
  CHECK(c->depth == model::Intrinsics{571.623, 571.623, 319.5, 239.5, 640, 480});
  CHECK(c->color_to_depth == Eigen::Matrix4d::Identity());
  REQUIRE(c->depth_scale.has_value());
  CHECK(*c->depth_scale == 1000);

  auto with = format::read_rgbd_calibration(
      write(dir.path() / "b.txt", std::string(kInfo) + "m_colorToDepthExtrinsics = 1 0 0 0.025 0 1 0 0 0 0 1 0 0 0 0 1\n"));
  REQUIRE(with.has_value());
  CHECK(with->color_to_depth(0, 3) == 0.025);
}

TEST_CASE("REC-14: ScanNet's <scene>.txt gives both cameras and its colorToDepthExtrinsics") {
  testing::TempDir dir;
  auto c = format::read_rgbd_calibration(write(dir.path() / "scene0000_00.txt",
                                               "colorHeight = 968\ncolorWidth = 1296\ndepthHeight = 480\ndepthWidth = 640\n"
                                               "fx_color = 1170.19\nfx_depth = 571.62\nfy_color = 1170.19\nfy_depth = 571.62\n"
                                               "mx_color = 647.75\nmx_depth = 319.5\nmy_color = 483.75\nmy_depth = 239.5\n"
                                               "colorToDepthExtrinsics = 0.999 0.0447 0 -0.0293 -0.0447 0.999 0 0.00087 "
                                               "0 0 1 0.0008 0 0 0 1\n"));
  REQUIRE_MESSAGE(c.has_value(), (c.has_value() ? "" : c.error().what()));
  CHECK(c->color.width == 1296);
  CHECK(c->depth.fx == 571.62);
  CHECK(c->color_to_depth(0, 3) == -0.0293);
  CHECK(!c->depth_scale.has_value());
}

TEST_CASE("REC-14: a calibration with a missing key, a bad number or a non-rigid extrinsic is an error naming file and key") {
  testing::TempDir dir;
  std::string missing = kInfo;
  missing.erase(missing.find("m_calibrationDepthIntrinsic"), std::string("m_calibrationDepthIntrinsic").size());
  auto e = format::read_rgbd_calibration(write(dir.path() / "missing.txt", missing));
  REQUIRE(!e.has_value());
  CHECK(std::string(e.error().what()).find("m_calibrationDepthIntrinsic") != std::string::npos);
  CHECK(std::string(e.error().what()).find("missing.txt") != std::string::npos);

  auto bad = format::read_rgbd_calibration(write(dir.path() / "bad.txt", std::string(kInfo) + "m_depthWidth = wide\n"));
  REQUIRE(!bad.has_value());
  CHECK(std::string(bad.error().what()).find("m_depthWidth") != std::string::npos);

  auto bent = format::read_rgbd_calibration(
      write(dir.path() / "bent.txt", std::string(kInfo) + "m_colorToDepthExtrinsics = 2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n"));
  REQUIRE(!bent.has_value());
  CHECK(std::string(bent.error().what()).find("not a rigid transform") != std::string::npos);

  auto neither = format::read_rgbd_calibration(write(dir.path() / "neither.txt", "fx = 3\n"));
  CHECK(!neither.has_value());
  CHECK(!format::read_rgbd_calibration(dir.path() / "absent.txt").has_value());
}
