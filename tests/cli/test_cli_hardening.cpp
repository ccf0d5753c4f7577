// The command line against hostile input (issue 23, items 8, 10, 11, 12): FIFOs named as inputs,
// image paths that leave the document's folder, pattern widths, label names with terminal escape
// sequences, a hand-edited dataset plan (spec/cli.md, spec/format.md FMT-70, spec/interop.md
// IO-55, IO-56, spec/dataset.md DS-36).
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <chrono>
#include <fstream>

#include "format/document_store.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/shared_data.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

testing::CommandResult scenemark(const std::vector<std::string>& args) { return testing::run_command(SM_CLI_PATH, args); }

// A generated room (scene.ply, trajectory.log, intrinsics.txt, color/, depth/) and a document
// of its mesh beside it.
struct Room {
  testing::TempDir dir;
  fs::path scene = dir.path() / "gen";
  std::string doc = (dir.path() / "gen" / "mesh.smk").string();
  Room() {
    auto r = scenemark({"--quiet", "generate", "--seed", "3", "--vertices", "10000", "--frames", "3", "--width", "64",
                        "--height", "48", "-o", scene.string()});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    auto imported = scenemark({"--quiet", "import", (scene / "scene.ply").string(), "-o", doc});
    REQUIRE_MESSAGE(imported.exit_code == 0, imported.err);
  }
  testing::CommandResult frames_add(const std::string& color) const {
    return scenemark({"--quiet", "frames", "add", doc, "--trajectory", (scene / "trajectory.log").string(), "--intrinsics",
                      (scene / "intrinsics.txt").string(), "--color", color});
  }
  std::string info() const { return scenemark({"info", doc}).out; }
};

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("FMT-70 a FIFO named as a mesh, an op log or a trajectory is refused at once, exit 3, naming it") {
  Room room;
  const fs::path fifo = room.dir.path() / "input.ply";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const auto start = std::chrono::steady_clock::now();
  auto mesh = scenemark({"--quiet", "import", fifo.string(), "-o", (room.dir.path() / "x.smk").string()});
  CHECK(mesh.exit_code == 3);
  CHECK(has(mesh.err, fifo.string() + ": it is a FIFO, not a regular file"));
  CHECK_FALSE(fs::exists(room.dir.path() / "x.smk"));
  auto apply = scenemark({"--quiet", "apply", room.doc, fifo.string()});
  CHECK(apply.exit_code == 3);
  CHECK(has(apply.err, "a FIFO"));
  auto trajectory = scenemark({"--quiet", "frames", "add", room.doc, "--trajectory", fifo.string(), "--format", "tum",
                               "--intrinsics", (room.scene / "intrinsics.txt").string()});
  CHECK(trajectory.exit_code == 3);
  CHECK(has(trajectory.err, "a FIFO"));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(20));
}

TEST_CASE("IO-55 an image pattern's width over 31 digits, or one that is no number, is a usage error naming the option") {
  Room room;
  for (const char* pattern : {"{:09999999999}", "color/{:032}.png", "color/{:x}.png", "color.png"}) {
    CAPTURE(pattern);
    auto r = room.frames_add(pattern);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, std::string("--color '") + pattern + "'"));
    CHECK(has(r.err, "N at most 31"));
    CHECK_FALSE(has(r.err, "internal error"));
  }
  auto widest = room.frames_add("color/{:031}.png");
  CHECK_MESSAGE(widest.exit_code == 0, widest.err);
  CHECK(has(room.info(), "frames        3"));
}

TEST_CASE("IO-56 frame image paths that leave the document's folder are refused when recorded, naming the path") {
  Room room;
  for (const char* pattern : {"../outside/c{}.png", "/etc/c{}.png", "color/../../c{}.png"}) {
    CAPTURE(pattern);
    auto r = room.frames_add(pattern);
    CHECK(r.exit_code == 4);
    CHECK(has(r.err, "IO-56"));
    CHECK(has(r.err, "--color"));
  }
  CHECK(has(room.info(), "frames        0"));

  // An op log's frame: the path is named, nothing is recorded.
  const fs::path log = room.dir.path() / "evil.jsonl";
  std::ofstream(log) << R"({"id": "00000000-0000-0000-0000-000000000000", "parent": "00000000-0000-0000-0000-000000000000", )"
                     << R"("author": "eve", "time_ms": 0, "title": "Add a frame", "gesture": "", "undoes": [], "ops": [)"
                     << R"({"op": "AddFrame", "position": 0, "frame": {"id": "0000000000000001", "intrinsics": {"fx": 500, )"
                     << R"("fy": 500, "cx": 32, "cy": 24, "width": 64, "height": 48}, "camera_to_world": [1, 0, 0, 0, 0, 1, 0, 0, )"
                     << R"(0, 0, 1, 0, 0, 0, 0, 1], "color_image": "../../../../../etc/passwd", "depth_image": "", "timestamp": 0}}]})"
                     << "\n";
  auto applied = scenemark({"--quiet", "apply", room.doc, log.string()});
  CHECK(applied.exit_code == 4);
  CHECK(has(applied.err, "'../../../../../etc/passwd' leads out of the document's folder"));
  CHECK(has(applied.err, "OP-12.3"));
  CHECK(has(room.info(), "frames        0"));

  // Inside the folder, and inside an explicit --image-root, images are read: the overlay then
  // stops only at the frame having no mask yet.
  auto inside = room.frames_add("color/{:06}.png");
  REQUIRE_MESSAGE(inside.exit_code == 0, inside.err);
  REQUIRE(scenemark({"--quiet", "save", room.doc}).exit_code == 0);
  auto overlay = scenemark({"--quiet", "mask", "overlay", room.doc, "--frame", "0", "-o", (room.dir.path() / "o.png").string()});
  CHECK(overlay.exit_code == 4);
  CHECK_MESSAGE(has(overlay.err, "has no mask"), overlay.err);
  const fs::path moved = room.dir.path() / "elsewhere" / "mesh.smk";
  fs::create_directories(moved.parent_path());
  fs::copy_file(room.doc, moved);
  auto lost = scenemark({"--quiet", "mask", "overlay", moved.string(), "--frame", "0", "-o", (room.dir.path() / "p.png").string()});
  CHECK(lost.exit_code == 3);  // the image is not beside the copy
  CHECK(has(lost.err, "color/000000.png"));
  auto rooted = scenemark({"--quiet", "mask", "overlay", moved.string(), "--frame", "0", "--image-root", room.scene.string(), "-o",
                           (room.dir.path() / "q.png").string()});
  CHECK(rooted.exit_code == 4);
  CHECK_MESSAGE(has(rooted.err, "has no mask"), rooted.err);
}

TEST_CASE("IO-56 reconstruct records images relative to --image-root and refuses frames outside it before any work") {
  Room room;
  const fs::path out = room.dir.path() / "apart" / "r.smk";
  fs::create_directories(out.parent_path());
  auto refused = scenemark({"--quiet", "reconstruct", room.scene.string(), "--trajectory", (room.scene / "trajectory.log").string(),
                            "--voxel", "0.04", "--truncation", "0.12", "-o", out.string()});
  CHECK(refused.exit_code == 4);
  CHECK(has(refused.err, "leads out of the document's folder"));
  CHECK(has(refused.err, "--image-root"));
  CHECK_FALSE(fs::exists(out));
  auto rooted = scenemark({"--quiet", "reconstruct", room.scene.string(), "--trajectory", (room.scene / "trajectory.log").string(),
                           "--voxel", "0.04", "--truncation", "0.12", "--image-root", room.scene.string(), "-o", out.string()});
  REQUIRE_MESSAGE(rooted.exit_code == 0, rooted.err);
  auto store = format::DocumentStore::open(out, format::OpenMode::read);
  REQUIRE(store);
  CHECK(store->history().current().frames().front().color_image == "color/000000.png");
}

TEST_CASE("CLI-82 label names, titles and errors are printed with control characters escaped, never raw") {
  Room room;
  const std::string evil = "red\x1b[31m\x1b]0;pwned\x07\xc2\x9b" "2J";
  auto created = scenemark({"labels", "create", room.doc, evil});
  REQUIRE_MESSAGE(created.exit_code == 0, created.err);
  CHECK_FALSE(has(created.out, "\x1b"));
  auto list = scenemark({"labels", "list", room.doc});
  REQUIRE(list.exit_code == 0);
  CHECK_FALSE(has(list.out, "\x1b"));
  CHECK_FALSE(has(list.out, "\x07"));
  CHECK_FALSE(has(list.out, "\xc2\x9b"));
  CHECK(has(list.out, "red\\e[31m\\e]0;pwned\\x07\\xc2\\x9b2J"));
  auto log = scenemark({"log", room.doc});
  CHECK_FALSE(has(log.out, "\x1b"));
  auto twice = scenemark({"labels", "create", room.doc, evil});
  CHECK(twice.exit_code != 0);
  CHECK_FALSE(has(twice.err, "\x1b"));
  // UTF-8 text stays as it is; JSON output escapes by JSON's rules.
  REQUIRE(scenemark({"labels", "create", room.doc, "Stuhl für Kinder"}).exit_code == 0);
  CHECK(has(scenemark({"labels", "list", room.doc}).out, "Stuhl für Kinder"));
  CHECK(has(scenemark({"labels", "list", room.doc, "--json"}).out, "\\u001b[31m"));
}

TEST_CASE("IO-6 the real scene0000_00 imports with its classes without --tsv (skipped without ../shared/data)") {
  const auto dir = testing::shared_data_dir() / "scannet" / "scene0000_00";
  if (!fs::exists(dir / "scene0000_00.aggregation.json")) {
    MESSAGE("skipped: ../shared/data/scannet/scene0000_00 is absent");
    return;
  }
  testing::TempDir tmp;
  auto r = scenemark({"import", "scannet", dir.string(), "-o", (tmp.path() / "real.smk").string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  // Unknown are only 'dishrack', in neither ScanNet map, and 'trashcan', which the v2 map spells
  // 'trash can' (IO-6); before, every label but the generator's 25 was.
  std::size_t unknown = 0;
  for (auto at = r.err.find("not in the built-in table"); at != std::string::npos; at = r.err.find("not in the built-in table", at + 1))
    ++unknown;
  CHECK(unknown == 2);
  CHECK(has(r.err, "'dishrack' is not in the built-in table"));
  CHECK(has(r.err, "'trashcan' is not in the built-in table"));
  auto store = format::DocumentStore::open(tmp.path() / "real.smk", format::OpenMode::read);
  REQUIRE(store);
  const auto* couch = store->history().current().label_by_name("couch");
  REQUIRE(couch);
  CHECK(couch->nyu40_id == 6);
  CHECK(couch->scannet_id == 6);
}
