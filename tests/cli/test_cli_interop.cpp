// The interchange verbs end to end (spec/cli.md CLI-12 …, spec/interop.md): import and export
// ScanNet and SceneNN folders, frames add; bad input exits non-zero and writes nothing.
#include <doctest/doctest.h>

#include <fstream>

#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/shared_data.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

testing::CommandResult scenemark(const std::vector<std::string>& args) { return testing::run_command(SM_CLI_PATH, args); }

// A generated room (ground truth with frames) in a fresh folder.
struct Generated {
  testing::TempDir dir;
  std::filesystem::path scene = dir.path() / "gen";
  std::string truth = (scene / "ground_truth.smk").string();
  Generated() {
    auto r = scenemark({"--quiet", "generate", "--seed", "8", "--vertices", "12000", "--frames", "4", "--width", "64",
                        "--height", "48", "-o", scene.string()});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  }
  std::string path(const std::string& name) const { return (dir.path() / name).string(); }
};

std::string info(const std::string& doc) { return scenemark({"info", doc}).out; }

std::string line_of(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
}

}  // namespace

TEST_CASE("CLI-12: export scannet then import scannet gives back the hierarchy and the labels") {
  Generated g;
  auto exported = scenemark({"--quiet", "export", "scannet", g.truth, "-o", g.path("scan")});
  REQUIRE_MESSAGE(exported.exit_code == 0, exported.err);
  CHECK(std::filesystem::exists(g.path("scan") + "/scene_vh_clean_2.0.010000.segs.json"));
  auto imported = scenemark({"--quiet", "import", "scannet", g.path("scan"), "-o", g.path("back.smk")});
  REQUIRE_MESSAGE(imported.exit_code == 0, imported.err);
  CHECK(imported.err.find("warning") == std::string::npos);
  const auto before = info(g.truth), after = info(g.path("back.smk"));
  CHECK(line_of(before, "hierarchy") == line_of(after, "hierarchy"));
  CHECK(line_of(before, "mesh") == line_of(after, "mesh"));
  CHECK(scenemark({"verify", g.path("back.smk")}).exit_code == 0);
  CHECK(scenemark({"log", g.path("back.smk")}).out.find("Import ScanNet scan") != std::string::npos);
  // The mesh form of import still works beside its subcommands.
  CHECK(scenemark({"--quiet", "import", (g.scene / "scene.ply").string(), "-o", g.path("mesh.smk")}).exit_code == 0);
  CHECK(scenemark({"--quiet", "import", (g.scene / "scene.ply").string()}).exit_code == 2);
}

TEST_CASE("CLI-13: malformed ScanNet input exits 4 naming the file and entry, and creates no document") {
  Generated g;
  REQUIRE(scenemark({"--quiet", "export", "scannet", g.truth, "-o", g.path("scan")}).exit_code == 0);
  const auto aggregation = g.path("scan") + "/scene.aggregation.json";
  const std::string text = *format::read_file(aggregation);
  std::ofstream(aggregation, std::ios::trunc) << text.substr(0, text.size() / 2);
  auto broken = scenemark({"--quiet", "import", "scannet", g.path("scan"), "-o", g.path("out.smk")});
  CHECK(broken.exit_code == 4);
  CHECK_MESSAGE(broken.err.find("scene.aggregation.json: byte") != std::string::npos, broken.err);
  CHECK_FALSE(std::filesystem::exists(g.path("out.smk")));

  std::ofstream(aggregation, std::ios::trunc) << R"({"segGroups":[{"id":0,"segments":[0],"label":"wall"}]})";
  std::ofstream(g.path("labels.tsv")) << "chair\ntable\n";
  auto missing = scenemark({"--quiet", "import", "scannet", g.path("scan"), "-o", g.path("out.smk"), "--tsv", g.path("labels.tsv")});
  CHECK(missing.exit_code == 4);
  CHECK_MESSAGE(missing.err.find("segGroups[0].label: the label 'wall' is not in the label table") != std::string::npos, missing.err);
  CHECK_FALSE(std::filesystem::exists(g.path("out.smk")));

  auto strict = scenemark({"--quiet", "import", "scannet", g.path("scan"), "-o", g.path("out.smk"), "--strict"});
  CHECK(strict.exit_code == 4);  // the aggregation lacks sceneId: a warning, an error with --strict
  CHECK(strict.err.find("scenemark: warning:") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(g.path("out.smk")));

  CHECK(scenemark({"--quiet", "import", "scannet", g.path("nowhere"), "-o", g.path("out.smk")}).exit_code == 3);
  // An export over a folder that holds files needs --force, and leaves it untouched without.
  const auto before = *format::read_file(g.path("scan") + "/scene_vh_clean_2.0.010000.segs.json");
  CHECK(scenemark({"--quiet", "export", "scannet", g.truth, "-o", g.path("scan")}).exit_code == 4);
  CHECK(*format::read_file(g.path("scan") + "/scene_vh_clean_2.0.010000.segs.json") == before);
}

TEST_CASE("CLI-14: export scenenn then import scenenn with intrinsics gives back hierarchy, labels and frames") {
  Generated g;
  auto exported = scenemark({"--quiet", "export", "scenenn", g.truth, "-o", g.path("nn"), "--scene", "061"});
  REQUIRE_MESSAGE(exported.exit_code == 0, exported.err);
  for (const char* f : {"/061.ply", "/061.xml", "/trajectory.log"}) CHECK(std::filesystem::exists(g.path("nn") + f));
  auto without = scenemark({"--quiet", "import", "scenenn", g.path("nn"), "-o", g.path("a.smk")});
  REQUIRE(without.exit_code == 0);
  CHECK(without.err.find("trajectory.log: not read into frames") != std::string::npos);
  auto with = scenemark({"--quiet", "import", "scenenn", g.path("nn"), "-o", g.path("b.smk"), "--intrinsics",
                         (g.scene / "intrinsics.txt").string()});
  REQUIRE_MESSAGE(with.exit_code == 0, with.err);
  const auto before = info(g.truth), after = info(g.path("b.smk"));
  CHECK(line_of(before, "hierarchy") == line_of(after, "hierarchy"));
  CHECK(line_of(before, "frames") == line_of(after, "frames"));
}

TEST_CASE("CLI-15: frames add records the trajectory as one change that undo takes back") {
  Generated g;
  const std::string doc = g.path("scene.smk");
  REQUIRE(scenemark({"--quiet", "import", (g.scene / "scene.ply").string(), "-o", doc}).exit_code == 0);
  auto added = scenemark({"--quiet", "frames", "add", doc, "--trajectory", (g.scene / "trajectory.log").string(), "--format",
                          "redwood", "--intrinsics", (g.scene / "intrinsics.txt").string(), "--color", "color/{:06}.png"});
  REQUIRE_MESSAGE(added.exit_code == 0, added.err);
  CHECK(line_of(info(doc), "frames") == "frames        4 (0 with masks)");
  CHECK(scenemark({"log", doc}).out.find("Add 4 frames from trajectory.log") != std::string::npos);
  REQUIRE(scenemark({"--quiet", "undo", doc}).exit_code == 0);
  CHECK(line_of(info(doc), "frames") == "frames        0 (0 with masks)");

  std::ofstream(g.path("tum.txt")) << "0.5 0 0 0 0 0 0 1\n0.6 1 0 0 0 0 0\n";
  auto bad = scenemark({"--quiet", "frames", "add", doc, "--trajectory", g.path("tum.txt"), "--format", "tum", "--fx", "500",
                        "--fy", "500", "--cx", "32", "--cy", "24", "--width", "64", "--height", "48"});
  CHECK(bad.exit_code == 4);
  CHECK(bad.err.find("tum.txt: line 2") != std::string::npos);
  auto no_camera = scenemark({"--quiet", "frames", "add", doc, "--trajectory", (g.scene / "trajectory.log").string()});
  CHECK(no_camera.exit_code == 4);
  CHECK(no_camera.err.find("the intrinsics lack fx, fy, cx, cy, width, height") != std::string::npos);
  CHECK(line_of(info(doc), "frames") == "frames        0 (0 with masks)");
}

TEST_CASE("CLI-12: the real scene0000_00 imports with its label map (skipped without ../shared/data)") {
  const auto dir = testing::shared_data_dir() / "scannet" / "scene0000_00";
  if (!std::filesystem::exists(dir / "scene0000_00.aggregation.json")) {
    MESSAGE("skipped: ../shared/data/scannet/scene0000_00 is absent");
    return;
  }
  testing::TempDir out;
  const std::string doc = (out.path() / "real.smk").string();
  const std::string tsv = (dir / "scannet-labels.combined.tsv").string();
  auto refused = scenemark({"--quiet", "import", "scannet", dir.string(), "-o", doc, "--tsv", tsv});
  CHECK(refused.exit_code == 4);  // 'dishrack' is in no label map
  auto imported = scenemark({"--quiet", "import", "scannet", dir.string(), "-o", doc, "--tsv", tsv, "--allow-unknown-labels"});
  REQUIRE_MESSAGE(imported.exit_code == 0, imported.err);
  CHECK(line_of(info(doc), "hierarchy") == "hierarchy     668 supervertices, 305 regions (55 labelled)");
  auto exported = scenemark({"--quiet", "export", "scannet", doc, "-o", (out.path() / "scan").string(), "--tsv", tsv});
  REQUIRE_MESSAGE(exported.exit_code == 0, exported.err);
  CHECK(std::filesystem::exists(out.path() / "scan" / "scene0000_00_vh_clean_2.labels.ply"));
}
