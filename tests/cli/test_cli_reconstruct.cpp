// scenemark reconstruct end to end (spec/reconstruction.md REC-13 …): a generated folder in, a
// document out whose frames point at the images; bad input exits non-zero and writes nothing.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "format/document_store.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

testing::CommandResult scenemark(const std::vector<std::string>& args) { return testing::run_command(SM_CLI_PATH, args); }

struct GeneratedFolder {
  testing::TempDir dir;
  fs::path scene = dir.path() / "gen";
  GeneratedFolder() {
    auto r = scenemark({"--quiet", "generate", "--seed", "3", "--vertices", "20000", "--frames", "4", "--width", "160",
                        "--height", "120", "-o", scene.string()});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  }
  testing::CommandResult reconstruct(const fs::path& out) const {
    return scenemark({"reconstruct", scene.string(), "--trajectory", (scene / "trajectory.log").string(), "--voxel", "0.04",
                      "--truncation", "0.12", "-o", out.string()});
  }
};

}  // namespace

TEST_CASE("REC-13: reconstruct writes a document with the mesh and frames whose paths are relative to it") {
  GeneratedFolder g;
  const fs::path out = g.scene / "reconstructed.smk";
  auto r = g.reconstruct(out);
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(r.err.find("fusing") != std::string::npos);  // progress on stderr
  auto store = format::DocumentStore::open(out, format::OpenMode::read);
  REQUIRE(store.has_value());
  const auto& doc = store->history().current();
  CHECK(doc.mesh().vertex_count() > 1000);
  REQUIRE(doc.frames().size() == 4);
  CHECK(doc.frames()[0].color_image == "color/000000.png");
  CHECK(doc.frames()[3].depth_image == "depth/000003.png");
  CHECK(doc.frames()[0].intrinsics.width == 160);
}

TEST_CASE("REC-13: a missing depth image exits non-zero, names the folder and writes nothing") {
  GeneratedFolder g;
  fs::remove(g.scene / "depth" / "000002.png");
  const fs::path out = g.scene / "reconstructed.smk";
  auto r = g.reconstruct(out);
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("depth") != std::string::npos);
  CHECK(!fs::exists(out));
}

TEST_CASE("REC-13: a depth image of the wrong kind or size exits non-zero, names the file and writes nothing") {
  GeneratedFolder g;
  // An 8-bit colour image where 16-bit depth belongs.
  fs::copy_file(g.scene / "color" / "000001.png", g.scene / "depth" / "000001.png", fs::copy_options::overwrite_existing);
  const fs::path out = g.scene / "reconstructed.smk";
  auto r = g.reconstruct(out);
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("000001.png") != std::string::npos);
  CHECK(!fs::exists(out));
  // Intrinsics that disagree with the images.
  r = scenemark({"reconstruct", g.scene.string(), "--trajectory", (g.scene / "trajectory.log").string(), "--fx", "100",
                 "--fy", "100", "--cx", "50", "--cy", "40", "--width", "100", "--height", "80", "-o", out.string()});
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("000000.png") != std::string::npos);
  CHECK(!fs::exists(out));
}

TEST_CASE("REC-13: a trajectory with a non-finite pose exits non-zero and writes nothing") {
  GeneratedFolder g;
  std::ofstream(g.scene / "bad.log") << "0 0 1\n1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  const fs::path out = g.scene / "reconstructed.smk";
  auto r = scenemark({"reconstruct", g.scene.string(), "--trajectory", (g.scene / "bad.log").string(), "-o", out.string()});
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("bad.log") != std::string::npos);
  CHECK(!fs::exists(out));
}

TEST_CASE("REC-22: reconstruct --mesh colours a given mesh from the frames, without depth, and stores the frames (poses refined)") {
  GeneratedFolder g;
  fs::remove_all(g.scene / "depth");  // a mesh and colour frames are all it needs
  const fs::path out = g.scene / "coloured.smk";
  auto r = scenemark({"reconstruct", g.scene.string(), "--trajectory", (g.scene / "trajectory.log").string(), "--mesh",
                      (g.scene / "scene.ply").string(), "--refine-poses", "-o", out.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  // REC-30: the flag reaches the command; REC-32: its two costs are over the same observations.
  CHECK(r.err.find("photometric cost over the same") != std::string::npos);
  auto store = format::DocumentStore::open(out, format::OpenMode::read);
  REQUIRE(store.has_value());
  const auto& doc = store->history().current();
  CHECK(doc.frames().size() == 4);
  CHECK(doc.metadata().at("source") == "scenemark reconstruct --mesh");
  CHECK(doc.mesh().has_colors());

  auto missing = scenemark({"reconstruct", g.scene.string(), "--trajectory", (g.scene / "trajectory.log").string(),
                            "--mesh", (g.scene / "absent.ply").string(), "-o", (g.scene / "x.smk").string()});
  CHECK(missing.exit_code != 0);
  CHECK(missing.err.find("absent.ply") != std::string::npos);
  CHECK(!fs::exists(g.scene / "x.smk"));
}

TEST_CASE("REC-14: reconstruct --calibration takes both cameras from ScanNet's _info.txt and rejects a depth image of the wrong size") {
  GeneratedFolder g;
  // The generated frames are registered 160×120: a calibration saying so fuses them as before.
  std::ofstream(g.scene / "scan_info.txt")
      << "m_colorWidth = 160\nm_colorHeight = 120\nm_depthWidth = 160\nm_depthHeight = 120\nm_depthShift = 1000\n"
         "m_calibrationColorIntrinsic = 131.25 0 79.5 0 0 131.25 59.5 0 0 0 1 0 0 0 0 1\n"
         "m_calibrationDepthIntrinsic = 131.25 0 79.5 0 0 131.25 59.5 0 0 0 1 0 0 0 0 1\n";
  const fs::path out = g.scene / "calibrated.smk";
  auto r = scenemark({"reconstruct", g.scene.string(), "--trajectory", (g.scene / "trajectory.log").string(), "--calibration",
                      (g.scene / "scan_info.txt").string(), "--voxel", "0.04", "--truncation", "0.12", "-o", out.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  auto store = format::DocumentStore::open(out, format::OpenMode::read);
  REQUIRE(store.has_value());
  CHECK(store->history().current().metadata().count("depth_intrinsics") == 1);

  // Depth said to be 640×480: the 160×120 depth images are refused, by name.
  std::ofstream(g.scene / "wrong_info.txt")
      << "m_colorWidth = 160\nm_colorHeight = 120\nm_depthWidth = 640\nm_depthHeight = 480\n"
         "m_calibrationColorIntrinsic = 131.25 0 79.5 0 0 131.25 59.5 0 0 0 1 0 0 0 0 1\n"
         "m_calibrationDepthIntrinsic = 525 0 319.5 0 0 525 239.5 0 0 0 1 0 0 0 0 1\n";
  auto wrong = scenemark({"reconstruct", g.scene.string(), "--trajectory", (g.scene / "trajectory.log").string(),
                          "--calibration", (g.scene / "wrong_info.txt").string(), "-o", (g.scene / "w.smk").string()});
  CHECK(wrong.exit_code != 0);
  CHECK(wrong.err.find("the depth intrinsics say 640x480") != std::string::npos);
  CHECK(!fs::exists(g.scene / "w.smk"));
}
