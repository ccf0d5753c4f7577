// The 2D segmentation verbs end to end (spec/frames2d.md FR2D-40 …, spec/cli.md): project,
// mask paint / overlay, export masks, eval oce2d, and the errors that leave files untouched.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "format/atomic_file.hpp"
#include "format/image_io.hpp"
#include "format/label_png.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
using testing::run_command;
namespace fs = std::filesystem;

namespace {

testing::CommandResult scenemark(const std::vector<std::string>& args) { return run_command(SM_CLI_PATH, args); }

struct Generated {
  testing::TempDir dir;
  fs::path scene = dir.path() / "scene";
  std::string truth = (scene / "ground_truth.smk").string();
  explicit Generated(const char* misregistration = "0") {
    auto r = scenemark({"--quiet", "generate", "--seed", "5", "--vertices", "30000", "--frames", "3", "--width", "160",
                        "--height", "120", "--misregistration", misregistration, "-o", scene.string()});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  }
  std::string bytes(const fs::path& p) const {
    auto data = format::read_file(p);
    return data ? *data : std::string();
  }
};

}  // namespace

TEST_CASE("FR2D-40: project records one change of masks, export masks writes ScanNet's and SceneNN's images") {
  Generated g;
  auto r = scenemark({"project", g.truth, "--align", "--depth-test", "--frames", "0-2"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(r.out.find("3 frame masks") != std::string::npos);
  CHECK(r.err.find("frame 3/3") != std::string::npos);  // progress on stderr
  auto log = scenemark({"log", g.truth});
  CHECK(log.out.find("Project and align regions into frames") != std::string::npos);

  const fs::path masks = g.dir.path() / "masks";
  r = scenemark({"--quiet", "export", "masks", g.truth, "-o", masks.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  auto label = format::read_png16(masks / "label" / "2.png");
  REQUIRE(label);
  CHECK(label->width == 160);
  auto instance = format::read_png8(masks / "instance" / "2.png");
  REQUIRE(instance);
  std::size_t labelled = 0;
  for (auto v : instance->pixels) labelled += v > 0;
  CHECK(labelled > 160 * 120 / 2);
  // Again without --force: refused, the folder as it was.
  const std::string before = g.bytes(masks / "label" / "2.png");
  CHECK(scenemark({"--quiet", "export", "masks", g.truth, "-o", masks.string()}).exit_code != 0);
  CHECK(g.bytes(masks / "label" / "2.png") == before);
  const fs::path packed = g.dir.path() / "packed";
  r = scenemark({"--quiet", "export", "masks", g.truth, "-o", packed.string(), "--packing", "scenenn"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  auto scenenn = format::read_packed_label_png(packed / "label" / "0.png");
  REQUIRE(scenenn);
  CHECK(scenenn->pixels.size() == 160u * 120u);
  // export scannet carries the same masks.
  const fs::path scan = g.dir.path() / "scan";
  r = scenemark({"--quiet", "export", "scannet", g.truth, "-o", scan.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(g.bytes(scan / "instance" / "2.png") == g.bytes(masks / "instance" / "2.png"));
}

TEST_CASE("FR2D-30: eval oce2d prints Table 3's rows, and the document's masks as a row of their own") {
  Generated g("2");
  auto r = scenemark({"eval", "oce2d", g.truth, "--truth", g.scene.string(), "--json"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["methods"].size() == 5);
  CHECK(j["methods"][0]["method"] == "projection");
  CHECK(j["methods"][4]["method"] == "local shape + continuity + smoothness");
  CHECK(j["frames"] == 3);
  // FR2D-32: leaving out the truth boundary pixels changes the projection's row (a misregistered
  // projection errs most along boundaries) and keeps every row.
  auto tolerant = scenemark({"eval", "oce2d", g.truth, "--truth", g.scene.string(), "--boundary-tolerance", "1", "--json"});
  REQUIRE_MESSAGE(tolerant.exit_code == 0, tolerant.err);
  const auto t = nlohmann::json::parse(tolerant.out);
  REQUIRE(t["methods"].size() == 5);
  CHECK(t["methods"][0]["oce"] != j["methods"][0]["oce"]);
  CHECK(scenemark({"eval", "oce2d", g.truth, "--truth", g.scene.string(), "--boundary-tolerance", "-1"}).exit_code != 0);
  REQUIRE(scenemark({"--quiet", "project", g.truth}).exit_code == 0);
  r = scenemark({"eval", "oce2d", g.truth, "--truth", g.scene.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(r.out.find("document") != std::string::npos);
  CHECK(r.out.find("local shape + smoothness") != std::string::npos);
  // A truth folder without masks: a clear error.
  r = scenemark({"eval", "oce2d", g.truth, "--truth", g.dir.path().string()});
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("no ground-truth mask for frame 0") != std::string::npos);
}

TEST_CASE("FR2D-20: mask paint and erase are changes that undo and redo, overlay writes a PNG") {
  Generated g;
  REQUIRE(scenemark({"--quiet", "project", g.truth, "--frames", "1"}).exit_code == 0);
  auto regions = scenemark({"regions", g.truth, "--json"});
  REQUIRE(regions.exit_code == 0);
  const auto rj = nlohmann::json::parse(regions.out);
  REQUIRE(rj.is_array());
  const std::string region = rj[0]["id"];
  auto r = scenemark({"mask", "paint", g.truth, "--frame", "1", "--object", region, "--polygon", "10,10;50,10;50,40;10,40"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(r.out.find("pixels of frame 1 painted") != std::string::npos);
  r = scenemark({"mask", "paint", g.truth, "--frame", "1", "--erase", "--brush", "20,20;30,25", "--radius", "3"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  const fs::path png = g.dir.path() / "overlay.png";
  r = scenemark({"mask", "overlay", g.truth, "--frame", "1", "-o", png.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  auto image = format::read_image(png);
  REQUIRE(image);
  CHECK(image->width == 160);
  CHECK(scenemark({"--quiet", "undo", g.truth}).exit_code == 0);
  CHECK(scenemark({"--quiet", "undo", g.truth}).exit_code == 0);
  CHECK(scenemark({"--quiet", "redo", g.truth}).exit_code == 0);
  auto log = scenemark({"log", g.truth});
  CHECK(log.out.find("Paint mask of frame 1") != std::string::npos);
  // Bad input: no shape, both --object and --erase, a frame that does not exist.
  const std::string before = g.bytes(g.truth);
  CHECK(scenemark({"mask", "paint", g.truth, "--frame", "1", "--object", region}).exit_code != 0);
  CHECK(scenemark({"mask", "paint", g.truth, "--frame", "1", "--object", region, "--erase", "--brush", "1,1"}).exit_code != 0);
  r = scenemark({"mask", "paint", g.truth, "--frame", "7", "--erase", "--brush", "1,1"});
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("frame 7 does not exist") != std::string::npos);
  CHECK(g.bytes(g.truth) == before);
}

TEST_CASE("FR2D-5: project names the frame whose image is missing or the wrong size, and records nothing") {
  Generated g;
  fs::remove(g.scene / "color" / "000001.png");
  const std::string before = g.bytes(g.truth);
  auto r = scenemark({"project", g.truth, "--align"});
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("frame 1") != std::string::npos);
  CHECK(r.err.find("000001.png") != std::string::npos);
  CHECK(g.bytes(g.truth) == before);
  REQUIRE(format::write_image(g.scene / "color" / "000001.png", algo::RgbImage(80, 60)).ok());
  r = scenemark({"project", g.truth, "--align"});
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("80×60") != std::string::npos);
  CHECK(scenemark({"project", g.truth, "--frames", "1-x"}).exit_code != 0);
  CHECK(g.bytes(g.truth) == before);
  CHECK(scenemark({"--quiet", "project", g.truth}).exit_code == 0);  // projection alone needs no image
}

TEST_CASE("FR2D-64: eval align measures the document's aligned masks against the projection, frames without a mask afresh") {
  testing::TempDir dir;
  const fs::path scene = dir.path() / "scene";
  auto r = scenemark({"--quiet", "generate", "--seed", "7", "--vertices", "30000", "--frames", "2", "--width", "320", "--height", "240",
                      "--misregistration", "1", "--clutter", "-o", scene.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  const std::string truth = (scene / "ground_truth.smk").string();
  r = scenemark({"--quiet", "project", truth, "--align", "--frames", "0"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  r = scenemark({"--quiet", "eval", "align", truth, "--json"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["frames"].size() == 2);
  CHECK(j["frames"][0]["mask"] == "document");
  CHECK(j["frames"][1]["mask"] == "fresh");
  for (const auto& f : j["frames"]) {
    CHECK(f["interior_kept"].get<double>() >= 0.995);
    CHECK(f["chords"].get<int>() == 0);
    CHECK(f["objects_lost"].get<int>() == 0);
    CHECK(f["boundary_pixels_before"].get<int>() > 0);
  }
  // The table form names the figures; bad input is an error that says what is wrong.
  r = scenemark({"--quiet", "eval", "align", truth, "--frames", "1"});
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("occlusion d") != std::string::npos);
  r = scenemark({"--quiet", "eval", "align", truth, "--frames", "9"});
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("frame 9") != std::string::npos);
  r = scenemark({"--quiet", "eval", "align", (dir.path() / "missing.smk").string()});
  CHECK(r.exit_code != 0);
}
