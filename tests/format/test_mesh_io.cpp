#include <doctest/doctest.h>

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "format/mesh_io.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/shared_data.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
using model::Face;
using model::MeshData;
using model::Rgb8;
using model::Vec3f;

namespace {

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Binary rows built by hand, in either byte order.
struct Bytes {
  std::string s;
  bool big_endian = false;
  template <typename T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_endian) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
    return *this;
  }
};

template <typename A, typename B>
bool same(const A& a, const B& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

bool same_mesh(const MeshData& a, const model::Mesh& b) {
  return same(a.positions, b.positions()) && same(a.faces, b.faces()) && same(a.colors, b.colors()) &&
         same(a.normals, b.normals());
}

bool mentions(const Error& e, const std::string& text) { return e.what().find(text) != std::string::npos; }

// Caps this process's address space for a scope, so a reader that trusts a hostile count fails
// with bad_alloc instead of quietly committing gigabytes.
class AddressSpaceLimit {
 public:
  explicit AddressSpaceLimit(std::size_t headroom) {
    getrlimit(RLIMIT_AS, &old_);
    std::size_t used_kb = 0;
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("VmSize:", 0) == 0) used_kb = std::stoull(line.substr(7));
    rlimit capped = old_;
    capped.rlim_cur = std::min<rlim_t>(old_.rlim_max, used_kb * 1024 + headroom);
    setrlimit(RLIMIT_AS, &capped);
  }
  ~AddressSpaceLimit() { setrlimit(RLIMIT_AS, &old_); }
  AddressSpaceLimit(const AddressSpaceLimit&) = delete;
  AddressSpaceLimit& operator=(const AddressSpaceLimit&) = delete;

 private:
  rlimit old_{};
};

// A 2 × 2 grid in ASCII, one face a quad, with colours.
const char* const kAsciiQuad =
    "ply\n"
    "format ascii 1.0\n"
    "comment hand written\n"
    "element vertex 5\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0 255 0 0\n"
    "1 0 0 0 255 0\n"
    "1 1 0 0 0 255\n"
    "0 1 0 10 20 30\n"
    "0.5 2.25 -1 1 2 3\n"
    "4 0 1 2 3\n"
    "3 3 2 4\n";

}  // namespace

TEST_CASE("a binary PLY written by write_ply reads back to exactly the same positions, faces and colours") {
  testing::TempDir dir;
  const auto mesh = testing::grid_mesh(23, 17);
  const auto path = dir.path() / "grid.ply";
  REQUIRE(format::write_ply(path, *mesh).ok());
  auto read = format::read_mesh(path);
  REQUIRE_MESSAGE(read, (read ? "" : read.error().what()));
  CHECK(read->normals.empty());
  CHECK(same_mesh(*read, *mesh));
}

TEST_CASE("write_ply keeps normals, and takes colours from the colours it is given over the mesh's own") {
  testing::TempDir dir;
  MeshData data;
  data.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(-1.5f, 1e-7f, 3e8f)};
  data.normals = {Vec3f(0, 0, 1), Vec3f(0, 0, 1), Vec3f(0, 0.6f, 0.8f), Vec3f(1, 0, 0)};
  data.colors = {Rgb8{1, 2, 3}, Rgb8{4, 5, 6}, Rgb8{7, 8, 9}, Rgb8{10, 11, 12}};
  data.faces = {Face{0, 1, 2}, Face{0, 2, 3}};
  auto mesh = model::Mesh::create(data);
  REQUIRE(mesh);
  const std::vector<Rgb8> painted = {Rgb8{200, 0, 0}, Rgb8{0, 200, 0}, Rgb8{0, 0, 200}, Rgb8{9, 9, 9}};
  REQUIRE(format::write_ply(dir.path() / "n.ply", **mesh, painted).ok());
  auto read = format::read_ply(dir.path() / "n.ply");
  REQUIRE(read);
  CHECK(same(read->positions, data.positions));
  CHECK(same(read->normals, data.normals));
  CHECK(same(read->faces, data.faces));
  CHECK(same(read->colors, painted));

  const std::vector<Rgb8> too_few(3);
  const Status wrong = format::write_ply(dir.path() / "bad.ply", **mesh, too_few);
  CHECK(wrong.error().code == ErrorCode::invalid_argument);
  CHECK_FALSE(std::filesystem::exists(dir.path() / "bad.ply"));
}

TEST_CASE("an ASCII PLY is read with its vertex colours, and its polygons become triangle fans") {
  testing::TempDir dir;
  const auto path = dir.path() / "quad.ply";
  write_bytes(path, kAsciiQuad);
  auto read = format::read_mesh(path);
  REQUIRE_MESSAGE(read, (read ? "" : read.error().what()));
  CHECK(same(read->positions, std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(1, 1, 0), Vec3f(0, 1, 0),
                                                 Vec3f(0.5f, 2.25f, -1)}));
  CHECK(same(read->faces, std::vector<Face>{Face{0, 1, 2}, Face{0, 2, 3}, Face{3, 2, 4}}));
  CHECK(same(read->colors, std::vector<Rgb8>{Rgb8{255, 0, 0}, Rgb8{0, 255, 0}, Rgb8{0, 0, 255}, Rgb8{10, 20, 30},
                                             Rgb8{1, 2, 3}}));
  CHECK(read->normals.empty());
}

TEST_CASE("ASCII, big-endian and little-endian PLY of the same mesh read to the same data") {
  testing::TempDir dir;
  const auto mesh = testing::grid_mesh(9, 7);
  const auto le = dir.path() / "le.ply";
  REQUIRE(format::write_ply(le, *mesh).ok());

  std::string ascii = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(mesh->vertex_count()) +
                      "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                      "property uchar green\nproperty uchar blue\nelement face " +
                      std::to_string(mesh->face_count()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  Bytes be{"ply\nformat binary_big_endian 1.0\nelement vertex " + std::to_string(mesh->vertex_count()) +
               "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
               "property uchar green\nproperty uchar blue\nelement face " +
               std::to_string(mesh->face_count()) + "\nproperty list uchar int vertex_indices\nend_header\n",
           true};
  for (std::size_t i = 0; i < mesh->vertex_count(); ++i) {
    const Vec3f& p = mesh->positions()[i];
    const Rgb8& c = mesh->colors()[i];
    char line[160];
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %d %d %d\n", p.x(), p.y(), p.z(), c[0], c[1], c[2]);
    ascii += line;
    be.put(p.x()).put(p.y()).put(p.z()).put(c[0]).put(c[1]).put(c[2]);
  }
  for (const Face& f : mesh->faces()) {
    ascii += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
    be.put(std::uint8_t{3}).put(std::int32_t(f[0])).put(std::int32_t(f[1])).put(std::int32_t(f[2]));
  }
  write_bytes(dir.path() / "ascii.ply", ascii);
  write_bytes(dir.path() / "be.ply", be.s);
  for (const std::string name : {"le.ply", "ascii.ply", "be.ply"}) {
    CAPTURE(name);
    auto read = format::read_ply(dir.path() / name);
    REQUIRE_MESSAGE(read, (read ? "" : read.error().what()));
    CHECK(same_mesh(*read, *mesh));
  }
}

TEST_CASE("an OBJ quad is read as two triangles sharing its first vertex") {
  testing::TempDir dir;
  const auto path = dir.path() / "quad.OBJ";
  write_bytes(path,
              "# a unit quad\n"
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
              "vn 0 0 1\n"
              "f 1//1 2//1 3//1 4//1\n");
  auto read = format::read_mesh(path);
  REQUIRE_MESSAGE(read, (read ? "" : read.error().what()));
  CHECK(same(read->positions, std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(1, 1, 0), Vec3f(0, 1, 0)}));
  CHECK(same(read->faces, std::vector<Face>{Face{0, 1, 2}, Face{0, 2, 3}}));
  CHECK(same(read->normals, std::vector<Vec3f>(4, Vec3f(0, 0, 1))));
  CHECK(read->colors.empty());
}

TEST_CASE("an OBJ face naming a vertex that does not exist is an error naming the face") {
  testing::TempDir dir;
  const auto path = dir.path() / "bad.obj";
  write_bytes(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  auto read = format::read_obj(path);
  REQUIRE_FALSE(read);
  CHECK(read.error().code == ErrorCode::corrupt_data);
  CHECK(mentions(read.error(), "face 1"));
  CHECK(mentions(read.error(), "bad.obj"));
}

TEST_CASE("a malformed OBJ line is an error naming the line, never an abort or a silent shift of indices") {
  testing::TempDir dir;
  const auto path = dir.path() / "bad.obj";
  const std::pair<const char*, const char*> cases[] = {
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf /1 2 3\n", "line 4: face 0"},  // OpenMesh asserts on this
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf //1 2 3\n", "line 5: face 0"},
      {"v 0 0 0\nv 1 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\n", "line 2: vertex 1"},  // OpenMesh would drop it
      {"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: vertex 1"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n", "line 4: face 0"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/a 3\n", "line 4: face 0"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "line 4: face 0 has 2 vertices"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n", "line 4: face 0"},
  };
  for (const auto& [text, where] : cases) {
    CAPTURE(text);
    write_bytes(path, text);
    auto read = format::read_obj(path);
    REQUIRE_FALSE(read);
    CHECK(read.error().code == ErrorCode::corrupt_data);
    CHECK(mentions(read.error(), where));
  }
}

TEST_CASE("a binary PLY with alpha, a double property, list properties and extra elements is read correctly") {
  testing::TempDir dir;
  Bytes b{"ply\nformat binary_little_endian 1.0\n"
          "comment elements before and after the mesh, and properties the reader does not know\n"
          "element camera 2\nproperty double focal\nproperty list uchar float params\n"
          "element vertex 4\n"
          "property float x\nproperty float y\nproperty float z\n"
          "property double quality\n"
          "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
          "property short label\n"
          "element face 2\n"
          "property uchar flags\n"
          "property list uchar uint vertex_index\n"
          "property list int short extra\n"
          "element note 1\nproperty int value\n"
          "end_header\n"};
  b.put(1.5).put(std::uint8_t{2}).put(1.0f).put(2.0f);
  b.put(2.5).put(std::uint8_t{0});
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.25f}};
  for (int i = 0; i < 4; ++i) {
    b.put(xyz[i][0]).put(xyz[i][1]).put(xyz[i][2]).put(0.5 * i);
    b.put(std::uint8_t(10 * i)).put(std::uint8_t(10 * i + 1)).put(std::uint8_t(10 * i + 2)).put(std::uint8_t{128});
    b.put(std::int16_t(-i));
  }
  b.put(std::uint8_t{7}).put(std::uint8_t{4}).put(0u).put(1u).put(2u).put(3u).put(std::int32_t{1}).put(std::int16_t{5});
  b.put(std::uint8_t{7}).put(std::uint8_t{3}).put(3u).put(2u).put(1u).put(std::int32_t{0});
  b.put(std::int32_t{42});
  const auto path = dir.path() / "extras.ply";
  write_bytes(path, b.s);

  auto read = format::read_mesh(path);
  REQUIRE_MESSAGE(read, (read ? "" : read.error().what()));
  REQUIRE(read->positions.size() == 4);
  for (int i = 0; i < 4; ++i) CHECK(read->positions[i] == Vec3f(xyz[i][0], xyz[i][1], xyz[i][2]));
  CHECK(same(read->colors, std::vector<Rgb8>{Rgb8{0, 1, 2}, Rgb8{10, 11, 12}, Rgb8{20, 21, 22}, Rgb8{30, 31, 32}}));
  CHECK(same(read->faces, std::vector<Face>{Face{0, 1, 2}, Face{0, 2, 3}, Face{3, 2, 1}}));
  CHECK(read->normals.empty());

  // The same file cut inside the trailing element is truncated, even though the mesh is complete.
  write_bytes(path, b.s.substr(0, b.s.size() - 1));
  CHECK_FALSE(format::read_mesh(path));
}

TEST_CASE("a binary PLY with double coordinates, float colours and normals out of order is read exactly") {
  testing::TempDir dir;
  Bytes b{"ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
          "property double z\nproperty double y\nproperty double x\n"
          "property float nz\nproperty float ny\nproperty float nx\n"
          "property float red\nproperty float green\nproperty float blue\n"
          "element face 1\nproperty list int int vertex_indices\nend_header\n"};
  for (int i = 0; i < 3; ++i) b.put(3.0 * i).put(2.0 * i).put(1.0 * i).put(1.0f).put(0.0f).put(0.0f).put(1.0f).put(0.5f).put(0.0f);
  b.put(std::int32_t{3}).put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{2});
  const auto path = dir.path() / "doubles.ply";
  write_bytes(path, b.s);
  auto read = format::read_ply(path);
  REQUIRE_MESSAGE(read, (read ? "" : read.error().what()));
  CHECK(same(read->positions, std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 2, 3), Vec3f(2, 4, 6)}));
  CHECK(same(read->normals, std::vector<Vec3f>(3, Vec3f(0, 0, 1))));
  CHECK(same(read->colors, std::vector<Rgb8>(3, Rgb8{255, 128, 0})));
  CHECK(same(read->faces, std::vector<Face>{Face{0, 1, 2}}));
}

TEST_CASE("a binary PLY cut at any byte offset is an error, never a crash") {
  testing::TempDir dir;
  const auto full = dir.path() / "full.ply";
  REQUIRE(format::write_ply(full, *testing::grid_mesh(4, 3)).ok());
  const std::string bytes = read_bytes(full);
  const auto cut = dir.path() / "cut.ply";
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    write_bytes(cut, bytes.substr(0, size));
    auto read = format::read_ply(cut);
    CAPTURE(size);
    REQUIRE_FALSE(read);
    CHECK((read.error().code == ErrorCode::corrupt_data));
    CHECK(mentions(read.error(), "cut.ply"));
  }
}

TEST_CASE("an ASCII PLY cut before its last value is an error, never a crash") {
  testing::TempDir dir;
  const std::string bytes = kAsciiQuad;
  const std::size_t last_value = bytes.find_last_of("0123456789");
  const auto cut = dir.path() / "cut.ply";
  for (std::size_t size = 0; size < last_value; ++size) {
    write_bytes(cut, bytes.substr(0, size));
    auto read = format::read_ply(cut);
    CAPTURE(size);
    CHECK_FALSE(read);
  }
}

TEST_CASE("an ASCII PLY value that is not a finite number of its type is an error naming the row") {
  testing::TempDir dir;
  const auto path = dir.path() / "values.ply";
  for (const std::string bad : {"nan", "1e99", "abc", "0x"}) {
    CAPTURE(bad);
    std::string ascii = kAsciiQuad;
    ascii.replace(ascii.find("0.5 2.25"), 3, bad);
    write_bytes(path, ascii);
    auto read = format::read_ply(path);
    REQUIRE_FALSE(read);
    CHECK(read.error().code == ErrorCode::corrupt_data);
    CHECK(mentions(read.error(), "element 'vertex' row 4"));
  }
  std::string ascii = kAsciiQuad;
  ascii.replace(ascii.find("10 20 30"), 2, "1.5");
  write_bytes(path, ascii);
  auto read = format::read_ply(path);
  REQUIRE_FALSE(read);
  CHECK(mentions(read.error(), "element 'vertex' row 3: property 'red'"));

  ascii = kAsciiQuad;
  ascii.replace(ascii.find("0.5 2.25"), 3, "+0.5");
  write_bytes(path, ascii);
  CHECK(format::read_ply(path));
}

TEST_CASE("a PLY header claiming more rows than the file can hold is an error, without a huge allocation") {
  testing::TempDir dir;
  const auto path = dir.path() / "liar.ply";
  for (const std::string count : {"1000000000000", "4000000000"}) {
    for (const std::string encoding : {"binary_little_endian", "binary_big_endian", "ascii"}) {
      CAPTURE(count);
      CAPTURE(encoding);
      write_bytes(path, std::string("ply\nformat ") + encoding + " 1.0\nelement vertex " + count +
                            "\nproperty float x\nproperty float y\nproperty float z\n"
                            "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
                            std::string(64, '\x01'));
      AddressSpaceLimit limit(std::size_t{512} << 20);
      auto read = format::read_ply(path);
      REQUIRE_FALSE(read);
      CHECK(read.error().code == ErrorCode::corrupt_data);
    }
  }
  // Faces too: 10^9 face rows in a file of a few hundred bytes.
  Bytes b{"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
          "property float z\nelement face 1000000000\nproperty list uchar int vertex_indices\nend_header\n"};
  for (int i = 0; i < 9; ++i) b.put(0.0f);
  b.put(std::uint8_t{3}).put(0).put(1).put(2);
  write_bytes(path, b.s);
  AddressSpaceLimit limit(std::size_t{512} << 20);
  auto read = format::read_ply(path);
  REQUIRE_FALSE(read);
  CHECK(mentions(read.error(), "1000000000"));
}

TEST_CASE("a PLY face index out of range is an error naming the face and the file") {
  testing::TempDir dir;
  const auto path = dir.path() / "range.ply";
  Bytes b{"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
          "property float z\nelement face 3\nproperty list uchar int vertex_indices\nend_header\n"};
  for (int i = 0; i < 9; ++i) b.put(float(i));
  b.put(std::uint8_t{3}).put(0).put(1).put(2);
  b.put(std::uint8_t{3}).put(0).put(1).put(2);
  b.put(std::uint8_t{3}).put(0).put(3).put(2);
  write_bytes(path, b.s);
  auto read = format::read_ply(path);
  REQUIRE_FALSE(read);
  CHECK(read.error().code == ErrorCode::corrupt_data);
  CHECK(mentions(read.error(), "face 2"));
  CHECK(mentions(read.error(), "range.ply"));

  // A negative index, and the same fault through the ASCII reader.
  b.s.resize(b.s.size() - 8);
  b.put(-1).put(2);
  write_bytes(path, b.s);
  read = format::read_ply(path);
  REQUIRE_FALSE(read);
  CHECK(mentions(read.error(), "face 2 names vertex -1"));

  std::string ascii = kAsciiQuad;
  ascii.replace(ascii.find("3 3 2 4"), 7, "3 3 2 5");
  write_bytes(path, ascii);
  read = format::read_ply(path);
  REQUIRE_FALSE(read);
  CHECK(read.error().code == ErrorCode::corrupt_data);
  CHECK(mentions(read.error(), "face 1"));
}

TEST_CASE("a PLY with a non-finite coordinate is an error naming the vertex") {
  testing::TempDir dir;
  const auto path = dir.path() / "nan.ply";
  Bytes b{"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
          "property float z\nend_header\n"};
  for (int i = 0; i < 9; ++i) b.put(i == 7 ? std::numeric_limits<float>::infinity() : float(i));
  write_bytes(path, b.s);
  auto read = format::read_ply(path);
  REQUIRE_FALSE(read);
  CHECK(read.error().code == ErrorCode::corrupt_data);
  CHECK(mentions(read.error(), "vertex 2"));

  // A double beyond float's range does not fit a position either.
  Bytes d{"ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
          "property double z\nend_header\n"};
  for (int i = 0; i < 6; ++i) d.put(i == 4 ? 1e300 : double(i));
  write_bytes(path, d.s);
  read = format::read_ply(path);
  REQUIRE_FALSE(read);
  CHECK(mentions(read.error(), "vertex 1 has a non-finite position"));
}

TEST_CASE("a malformed PLY header is an error naming the file and the line") {
  testing::TempDir dir;
  const auto path = dir.path() / "header.ply";
  const char* const headers[] = {
      "",
      "plyx\n",
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty floot x\nend_header\n",
      "ply\nformat binary_middle_endian 1.0\nend_header\n",
      "ply\nelement vertex 3\nformat ascii 1.0\nend_header\n",
      "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n",
      "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
      ("ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
       "property float z\nelement face 0\nproperty uchar vertex_indices\nend_header\n"),
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
  };
  for (const std::string header : headers) {
    CAPTURE(header);
    write_bytes(path, header);
    auto read = format::read_ply(path);
    REQUIRE_FALSE(read);
    CHECK(mentions(read.error(), "header.ply"));
  }
  write_bytes(path, "ply\nformat ascii 1.0\nelement vertex 1\nproperty floot x\nend_header\n");
  CHECK(mentions(format::read_ply(path).error(), "header line 4"));
}

TEST_CASE("reading a mesh with an unknown extension is an error naming the file") {
  auto read = format::read_mesh("/some/dir/scan.stl");
  REQUIRE_FALSE(read);
  CHECK(read.error().code == ErrorCode::unsupported);
  CHECK(mentions(read.error(), "/some/dir/scan.stl"));
  CHECK_FALSE(format::read_mesh("/some/dir/scan"));
  auto missing = format::read_mesh("/nonexistent/scan.PLY");
  REQUIRE_FALSE(missing);
  CHECK(missing.error().code == ErrorCode::io);
  CHECK(mentions(missing.error(), "/nonexistent/scan.PLY"));
}

TEST_CASE("the ScanNet scene0000_00 mesh reads with 81,369 vertices, 153,587 faces and colours") {
  const std::filesystem::path scan = sm::testing::shared_data_dir() / "scannet/scene0000_00/scene0000_00_vh_clean_2.ply";
  if (!std::filesystem::exists(scan)) {
    MESSAGE("skipped: " << scan << " is absent");
    return;
  }
  auto read = format::read_mesh(scan);
  REQUIRE_MESSAGE(read, (read ? "" : read.error().what()));
  CHECK(read->positions.size() == 81369);
  CHECK(read->faces.size() == 153587);
  CHECK(read->colors.size() == 81369);
  auto mesh = model::Mesh::create(std::move(*read));
  CHECK(mesh);
}

TEST_CASE("FMT-54 a PLY header with a control character is refused, naming line and column") {
  // Found by fuzz_ply: OpenMesh splits header words at \v where a reader splitting at spaces sees
  // one word, so "element element\v…" meant different elements to the guard and to OpenMesh.
  testing::TempDir dir;
  const auto path = dir.path() / "vt.ply";
  static const char header[] =
      "ply\nformat binary_big_endian 1.0\nelement element\v\0\0vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  write_bytes(path, std::string(header, sizeof header - 1) + std::string(36, '\0'));
  auto read = format::read_mesh(path);
  REQUIRE_FALSE(read);
  CHECK_MESSAGE(read.error().what().find("header line 3: control character 0x0b at column 16") != std::string::npos,
                read.error().what());
}
