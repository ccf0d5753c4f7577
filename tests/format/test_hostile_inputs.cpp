// Hostile input files met by the readers (issue 23, items 8, 9, 12, 13): FIFOs and other
// non-regular files, OBJ files that are no meshes, material libraries, out-of-range doubles,
// repeated keys, many labels, and what a ScanNet round trip keeps (spec/format.md FMT-70 …,
// spec/interop.md).
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <sstream>
#include <thread>

#include "format/atomic_file.hpp"
#include "format/camera_poses.hpp"
#include "format/dataset_files.hpp"
#include "format/frame_images.hpp"
#include "format/image_io.hpp"
#include "format/input_file.hpp"
#include "format/mesh_io.hpp"
#include "format/oplog.hpp"
#include "format/ply_binary.hpp"
#include "format/scannet_files.hpp"
#include "format/scenenn_interop.hpp"
#include "ops/scannet_categories.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& path, const std::string& text) {
  REQUIRE(format::write_atomically(path, [&](int fd) {
    return format::write_all(fd, std::as_bytes(std::span(text.data(), text.size())), path.string());
  }));
}

// A FIFO no one writes to. Should a reader block on it (the bug), a watchdog opens its write end
// after a few seconds and closes it, so the reader sees an empty file and the test fails instead of
// hanging.
class Fifo {
 public:
  explicit Fifo(fs::path path) : path_(std::move(path)) {
    REQUIRE(::mkfifo(path_.c_str(), 0600) == 0);
    watchdog_ = std::thread([this] {
      for (int i = 0; i < 50 && !done_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (done_) return;
      const int fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK);  // succeeds only while a reader waits
      if (fd >= 0) ::close(fd);
    });
  }
  ~Fifo() {
    done_ = true;
    watchdog_.join();
  }
  Fifo(const Fifo&) = delete;
  Fifo& operator=(const Fifo&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  std::atomic<bool> done_{false};
  std::thread watchdog_;
};

template <typename R>
void check_refused_as_fifo(const R& r) {
  REQUIRE_FALSE(r);
  CHECK(r.error().code == ErrorCode::io);
  CHECK(r.error().what().find("a FIFO, not a regular file") != std::string::npos);
}

}  // namespace

TEST_CASE("FMT-70 every reader refuses a FIFO named as its input, naming it, instead of blocking") {
  testing::TempDir dir;
  const auto start = std::chrono::steady_clock::now();
  for (const char* name : {"scene.ply", "mesh.obj", "scene.segs.json", "scene.aggregation.json", "poses.txt",
                           "trajectory.log", "scene.xml", "image.png", "plan.json", "changes.jsonl"}) {
    CAPTURE(name);
    Fifo fifo(dir.path() / name);
    const fs::path& p = fifo.path();
    check_refused_as_fifo(format::read_file(p));
    const std::string n = name;
    if (n.ends_with(".ply")) {
      check_refused_as_fifo(format::read_mesh(p));
      check_refused_as_fifo(format::load_file(p));
    } else if (n.ends_with(".obj")) {
      check_refused_as_fifo(format::read_mesh(p));
    } else if (n == "scene.segs.json") {
      check_refused_as_fifo(format::read_scannet_segs(p));
    } else if (n == "scene.aggregation.json") {
      check_refused_as_fifo(format::read_scannet_aggregation(p));
    } else if (n == "poses.txt") {
      check_refused_as_fifo(format::read_trajectory(p, format::TrajectoryFormat::tum));
      check_refused_as_fifo(format::read_intrinsics(p, {}));
    } else if (n == "trajectory.log") {
      check_refused_as_fifo(format::read_trajectory(p, format::TrajectoryFormat::redwood));
    } else if (n == "image.png") {
      check_refused_as_fifo(format::read_image(p));
    } else if (n == "plan.json") {
      check_refused_as_fifo(format::read_dataset_plan(p));
    } else if (n == "changes.jsonl") {
      check_refused_as_fifo(format::InputStream::open(p));
    }
  }
  // Refused at once: no reader waited for the watchdog.
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(4));
}

TEST_CASE("FMT-70 a directory or a device named as an input file is refused with what it is") {
  testing::TempDir dir;
  auto folder = format::read_file(dir.path());
  REQUIRE_FALSE(folder);
  CHECK(folder.error().what().find("a directory, not a regular file") != std::string::npos);
  auto zero = format::read_file("/dev/zero");
  REQUIRE_FALSE(zero);
  CHECK(zero.error().what().find("a character device") != std::string::npos);
  // Regular files and symbolic links to them read as before.
  write_text(dir.path() / "a.txt", "hello");
  fs::create_symlink(dir.path() / "a.txt", dir.path() / "link.txt");
  auto linked = format::read_file(dir.path() / "link.txt");
  REQUIRE(linked);
  CHECK(*linked == "hello");
}

TEST_CASE("FMT-71 an OBJ's mtllib is never opened: a FIFO or /dev/zero as material library does not block or fill memory") {
  testing::TempDir dir;
  Fifo fifo(dir.path() / "materials.mtl");
  const std::string body = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  write_text(dir.path() / "fifo.obj", "mtllib materials.mtl\nmtllib " + fifo.path().string() + "\n" + body);
  write_text(dir.path() / "zero.obj", "  mtllib /dev/zero\n" + body);
  const auto start = std::chrono::steady_clock::now();
  for (const char* name : {"fifo.obj", "zero.obj"}) {
    CAPTURE(name);
    auto mesh = format::read_mesh(dir.path() / name);
    REQUIRE_MESSAGE(mesh, mesh.error().what());
    CHECK(mesh->positions.size() == 3);
    CHECK(mesh->faces.size() == 1);
  }
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(4));
}

TEST_CASE("FMT-72 an empty, comment-only or binary .obj is an error, not a mesh without vertices") {
  testing::TempDir dir;
  write_text(dir.path() / "empty.obj", "");
  write_text(dir.path() / "comments.obj", "# nothing here\n\n");
  std::string binary(512, '\0');
  for (std::size_t i = 0; i < binary.size(); ++i) binary[i] = static_cast<char>(i * 37);
  write_text(dir.path() / "binary.obj", binary);
  for (const char* name : {"empty.obj", "comments.obj"}) {
    auto mesh = format::read_mesh(dir.path() / name);
    REQUIRE_FALSE(mesh);
    CHECK(mesh.error().code == ErrorCode::corrupt_data);
    CHECK(mesh.error().what().find("no vertex line") != std::string::npos);
  }
  auto mesh = format::read_mesh(dir.path() / "binary.obj");
  REQUIRE_FALSE(mesh);
  CHECK(mesh.error().code == ErrorCode::corrupt_data);
  CHECK(mesh.error().what().find("byte 0 is NUL: the file is binary") != std::string::npos);
}

TEST_CASE("FMT-52 an ASCII PLY double beyond a float's range is named as such, not as a body that ends early") {
  testing::TempDir dir;
  write_text(dir.path() / "big.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1e39 0 0\n0 1 0\n3 0 1 2\n");
  auto mesh = format::read_mesh(dir.path() / "big.ply");
  REQUIRE_FALSE(mesh);
  CHECK(mesh.error().code == ErrorCode::corrupt_data);
  const std::string what = mesh.error().what();
  CHECK(what.find("row 1: property 'x' is '1e39', beyond ±3.4e38") != std::string::npos);
  CHECK(what.find("ends early") == std::string::npos);
  // A double inside the range still reads.
  write_text(dir.path() / "ok.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1e30 0 0\n0 1 0\n3 0 1 2\n");
  CHECK(format::read_mesh(dir.path() / "ok.ply"));
}

TEST_CASE("IO-7 a repeated segIndices key keeps the later array and is reported") {
  auto segs = format::parse_scannet_segs(R"({"sceneId": "s", "segIndices": [0, 0, 1], "segIndices": [4, 4, 4, 4]})", "s.segs.json");
  REQUIRE(segs);
  CHECK(segs->seg_indices.size() == 4);
  bool reported = false;
  for (const auto& w : segs->warnings) reported |= w.find("segIndices") != std::string::npos && w.find("twice") != std::string::npos;
  CHECK(reported);
  auto once = format::parse_scannet_segs(R"({"sceneId": "s", "segIndices": [0, 0, 1]})", "s.segs.json");
  REQUIRE(once);
  CHECK(once->warnings.empty());
}

TEST_CASE("IO-40 SceneNN XML: line numbers and repeated ids stay right when the reader counts lines as it goes") {
  std::string xml = "<annotation>\n";
  for (int i = 0; i < 3000; ++i) xml += "<label id=\"" + std::to_string(i % 1000) + "\" text=\"t" + std::to_string(i) + "\"/>\n";
  xml += "</annotation>\n";
  auto parsed = format::parse_scenenn_xml(xml, "s.xml");
  REQUIRE(parsed);
  REQUIRE(parsed->objects.size() == 1000);
  // The later element of each id wins, in the order of their last appearance.
  CHECK(parsed->objects.front().id == 0);
  CHECK(parsed->objects.front().text == "t2000");
  CHECK(parsed->objects.front().line == 2002);
  CHECK(parsed->objects.back().text == "t2999");
  CHECK(parsed->objects.back().line == 3001);
  REQUIRE(parsed->warnings.size() == 2000);
  CHECK(parsed->warnings.front() == "s.xml: line 1002: <label id=\"0\"> repeats the id of line 2; the later element is used");
  CHECK(parsed->warnings.back() == "s.xml: line 3001: <label id=\"999\"> repeats the id of line 1001; the later element is used");
}

TEST_CASE("IO-6 the built-in table is ScanNet's whole v2 label map: raw categories of real scans have their classes") {
  const auto couch = ops::scannet_category("couch");
  REQUIRE(couch);
  CHECK(couch->scannet_id == 6);
  CHECK(couch->nyu40_id == 6);
  CHECK(couch->category == "couch");
  const auto ball = ops::scannet_category("ball");
  REQUIRE(ball);
  CHECK(ball->scannet_id == 168);
  CHECK(ball->nyu40_id == 40);
  const auto books = ops::scannet_category("books");
  REQUIRE(books);
  CHECK(books->category == "book");
  CHECK(ops::kScannetV2LabelMapSize == 607);
  for (std::size_t i = 1; i < ops::kScannetV2LabelMapSize; ++i)
    REQUIRE(ops::kScannetV2LabelMap[i - 1].raw_category < ops::kScannetV2LabelMap[i].raw_category);
  CHECK_FALSE(ops::scannet_category("dishrack"));  // in neither map (IO-6)
  CHECK_FALSE(ops::scannet_category("Couch"));     // names compare exactly
}

TEST_CASE("IO-56 a frame's image path must stay inside the folder it is read from") {
  for (const char* good : {"", "color/000001.png", "a/../color/1.png", "./c.png", "color/./x/../1.png"}) {
    CAPTURE(good);
    CHECK_FALSE(model::image_path_problem(good));
  }
  for (const char* bad : {"/etc/passwd", "../outside/c1.png", "../../../../../etc/passwd", "color/../../x.png", "..", "."}) {
    CAPTURE(bad);
    CHECK(model::image_path_problem(bad));
  }
  CHECK(model::image_path_problem("/etc/passwd")->find("is absolute") != std::string::npos);
  CHECK(model::image_path_problem("../x.png")->find("'../x.png' leads out of the document's folder") != std::string::npos);
  auto file = format::frame_image_file("/data/scene", "../../../../../etc/passwd");
  REQUIRE_FALSE(file);
  CHECK(file.error().code == ErrorCode::invalid_argument);
  CHECK(file.error().what().find("../../../../../etc/passwd") != std::string::npos);
  auto inside = format::frame_image_file("/data/scene", "color/../color/1.png");
  REQUIRE(inside);
  CHECK(*inside == fs::path("/data/scene/color/1.png"));
}
