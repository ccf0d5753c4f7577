#include "format/mesh_io.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <span>
#include <streambuf>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "format/atomic_file.hpp"
#include "format/buffered_writer.hpp"
#include "format/input_file.hpp"
#include "format/ply_binary.hpp"

namespace sm::format {

namespace {

Error corrupt(const std::filesystem::path& path, const std::string& what) {
  return Error(ErrorCode::corrupt_data, path.string() + ": " + what);
}

Error unsupported(const std::filesystem::path& path, const std::string& what) {
  return Error(ErrorCode::unsupported, path.string() + ": " + what);
}

// ---- OpenMesh ----

// OpenMesh's readers keep per-file state in global singletons, and its log streams are global:
// one read at a time.
std::mutex& openmesh_mutex() {
  static std::mutex mutex;
  return mutex;
}

// Libraries never print: OpenMesh's streams are off while it reads, and whatever it buffered
// meanwhile is dropped before they are restored.
class QuietOpenMesh {
 public:
  QuietOpenMesh() : err_(::omerr().is_enabled()), log_(::omlog().is_enabled()), out_(::omout().is_enabled()) {
    ::omerr().disable();
    ::omlog().disable();
    ::omout().disable();
  }
  ~QuietOpenMesh() {
    ::omerr().flush();
    ::omlog().flush();
    ::omout().flush();
    if (err_) ::omerr().enable();
    if (log_) ::omlog().enable();
    if (out_) ::omout().enable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

 private:
  bool err_, log_, out_;
};

std::uint8_t to_channel(float v) {
  return static_cast<std::uint8_t>(std::isnan(v) ? 0.0f : std::clamp(std::round(v * 255.0f), 0.0f, 255.0f));
}

// Receives OpenMesh's reader callbacks straight into MeshData, in file order. Faces are checked
// as they arrive; the first problem is kept and later faces are ignored.
class MeshDataImporter final : public OpenMesh::IO::BaseImporter {
 public:
  using VertexHandle = OpenMesh::VertexHandle;
  using FaceHandle = OpenMesh::FaceHandle;
  using HalfedgeHandle = OpenMesh::HalfedgeHandle;
  using EdgeHandle = OpenMesh::EdgeHandle;

  // Faces are checked against `vertex_count`, known before they arrive (a PLY element may come
  // after the faces).
  explicit MeshDataImporter(std::uint64_t vertex_count) : vertex_count_(vertex_count) {}

  model::MeshData data;
  std::optional<std::string> problem;
  std::size_t source_faces = 0;  // faces as the file counts them, before triangulation
  bool colors_seen = false, normals_seen = false;

  VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    data.positions.emplace_back(p[0], p[1], p[2]);
    if (colors_seen) data.colors.push_back({0, 0, 0});
    if (normals_seen) data.normals.emplace_back(0.0f, 0.0f, 0.0f);
    return VertexHandle(static_cast<int>(data.positions.size() - 1));
  }
  VertexHandle add_vertex() override { return add_vertex(OpenMesh::Vec3f(0.0f, 0.0f, 0.0f)); }

  FaceHandle add_face(const VHandles& corners) override {
    const std::size_t face = source_faces++;
    if (problem) return FaceHandle();
    if (corners.size() < 3) {
      problem = "face " + std::to_string(face) + " has " + std::to_string(corners.size()) +
                " vertices; a face needs at least 3";
      return FaceHandle();
    }
    for (const VertexHandle v : corners)
      if (v.idx() < 0 || static_cast<std::uint64_t>(v.idx()) >= vertex_count_) {
        problem = "face " + std::to_string(face) + " names vertex " + std::to_string(v.idx()) + ", but the file has " +
                  std::to_string(vertex_count_) + " vertices";
        return FaceHandle();
      }
    const std::size_t first = data.faces.size();
    const auto index = [&](std::size_t k) { return static_cast<std::uint32_t>(corners[k].idx()); };
    for (std::size_t k = 2; k < corners.size(); ++k) data.faces.push_back({index(0), index(k - 1), index(k)});
    return FaceHandle(static_cast<int>(first));
  }

  void set_point(VertexHandle v, const OpenMesh::Vec3f& p) override {
    if (valid(v)) data.positions[v.idx()] = model::Vec3f(p[0], p[1], p[2]);
  }
  void set_normal(VertexHandle v, const OpenMesh::Vec3f& n) override {
    if (!valid(v)) return;
    if (!normals_seen) {
      normals_seen = true;
      data.normals.assign(data.positions.size(), model::Vec3f(0.0f, 0.0f, 0.0f));
    }
    data.normals[v.idx()] = model::Vec3f(n[0], n[1], n[2]);
  }
  void set_normal(VertexHandle v, const OpenMesh::Vec3d& n) override { set_normal(v, OpenMesh::Vec3f(n)); }
  void set_color(VertexHandle v, const OpenMesh::Vec3uc& c) override { color(v, {c[0], c[1], c[2]}); }
  void set_color(VertexHandle v, const OpenMesh::Vec4uc& c) override { color(v, {c[0], c[1], c[2]}); }
  void set_color(VertexHandle v, const OpenMesh::Vec3f& c) override {
    color(v, {to_channel(c[0]), to_channel(c[1]), to_channel(c[2])});
  }
  void set_color(VertexHandle v, const OpenMesh::Vec4f& c) override {
    color(v, {to_channel(c[0]), to_channel(c[1]), to_channel(c[2])});
  }

  std::size_t n_vertices() const override { return data.positions.size(); }
  std::size_t n_faces() const override { return data.faces.size(); }
  std::size_t n_edges() const override { return 0; }

  // What a triangle soup does not keep: connectivity, texture coordinates, face and edge
  // attributes, status flags, materials.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_status(HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_status(EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_status(FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_color(EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4f&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  bool valid(VertexHandle v) const {
    return v.idx() >= 0 && static_cast<std::size_t>(v.idx()) < data.positions.size();
  }
  void color(VertexHandle v, model::Rgb8 c) {
    if (!valid(v)) return;
    if (!colors_seen) {
      colors_seen = true;
      data.colors.assign(data.positions.size(), model::Rgb8{0, 0, 0});
    }
    data.colors[v.idx()] = c;
  }

  std::uint64_t vertex_count_ = 0;
};

// What the guard in front of OpenMesh established, to check OpenMesh's work against.
struct Expectation {
  bool ply = false;                    // the stream must end in a good state
  std::uint64_t vertices = 0;          // exactly this many
  std::optional<std::uint64_t> faces;  // exactly this many (OBJ: OpenMesh drops faces that repeat a vertex)
};

// A read-only stream over bytes already in memory. OpenMesh's OBJ reader reads the stream twice
// (it seeks back to the start), so seeking is supported.
class MemoryBuffer : public std::streambuf {
 public:
  explicit MemoryBuffer(std::span<char> bytes) { setg(bytes.data(), bytes.data(), bytes.data() + bytes.size()); }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override {
    if (!(which & std::ios_base::in)) return pos_type(off_type(-1));
    const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
    const off_type to = base + off;
    if (to < 0 || to > egptr() - eback()) return pos_type(off_type(-1));
    setg(eback(), eback() + to, egptr());
    return pos_type(to);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }
};

Result<model::MeshData> read_with_openmesh(std::istream& in, const std::filesystem::path& path, const char* extension,
                                           const Expectation& expected) {
  std::lock_guard lock(openmesh_mutex());
  QuietOpenMesh quiet;

  MeshDataImporter importer(expected.vertices);
  // Counts the guards checked against the file's size.
  importer.data.positions.reserve(static_cast<std::size_t>(expected.vertices));
  if (expected.faces) importer.data.faces.reserve(static_cast<std::size_t>(*expected.faces));
  OpenMesh::IO::Options options;
  options += OpenMesh::IO::Options::VertexColor;
  options += OpenMesh::IO::Options::VertexNormal;
  const bool read = OpenMesh::IO::IOManager().read(in, extension, importer, options);
  if (in.bad()) return Error(ErrorCode::io, "cannot read " + path.string());
  // A failed extraction leaves OpenMesh reading stale values; that, not what it made of them,
  // is the error to report.
  if (expected.ply && in.fail())
    return corrupt(path, "the body ends early or holds a value that is not a number (after " +
                             std::to_string(importer.data.positions.size()) + " vertices and " +
                             std::to_string(importer.source_faces) + " faces)");
  if (importer.problem) return corrupt(path, *importer.problem);
  if (!read) return corrupt(path, "OpenMesh cannot parse the file as " + std::string(extension));
  if (importer.data.positions.size() != expected.vertices || (expected.faces && importer.source_faces != *expected.faces))
    return corrupt(path, "the file declares " + std::to_string(expected.vertices) + " vertices and " +
                             (expected.faces ? std::to_string(*expected.faces) : std::string("some")) +
                             " faces, but OpenMesh read " + std::to_string(importer.data.positions.size()) + " and " +
                             std::to_string(importer.source_faces));
  model::MeshData data = std::move(importer.data);
  if (!options.vertex_has_color()) data.colors.clear();
  if (!options.vertex_has_normal()) data.normals.clear();
  for (std::size_t i = 0; i < data.positions.size(); ++i) {
    const bool position_ok = data.positions[i].allFinite();
    if (!position_ok || (!data.normals.empty() && !data.normals[i].allFinite()))
      return corrupt(path, "vertex " + std::to_string(i) + " has a non-finite " + (position_ok ? "normal" : "position"));
  }
  return data;
}

// ---- guards in front of OpenMesh's PLY reader ----

bool is_colour_name(const std::string& name) {
  return name == "red" || name == "green" || name == "blue" || name == "alpha" || name == "diffuse_red" ||
         name == "diffuse_green" || name == "diffuse_blue";
}

// OpenMesh reads lists only as the face's vertex indices, 32-bit counts, and a few type
// combinations; anything else it misreads or reports on stderr, so it is refused here.
Status check_openmesh_can_read(const PlyHeader& header, const PlyMeshLayout& layout, const std::filesystem::path& path) {
  const bool binary = header.encoding != PlyEncoding::ascii;
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const PlyElement& e = header.elements[i];
    if (e.count > 0xFFFFFFFFull)
      return unsupported(path, "element '" + e.name + "' has " + std::to_string(e.count) + " rows, more than 2^32 - 1");
    const bool is_face = layout.face_element && i == *layout.face_element;
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const PlyProperty& prop = e.properties[p];
      const std::string where = "property '" + prop.name + "' of element '" + e.name + "'";
      if (is_face && p == layout.vertex_indices) {
        const std::string& c = prop.count_type_name;
        if (c != "uchar" && c != "uint8" && c != "uint16" && c != "int")
          return unsupported(path, where + " has list count type " + c +
                                       "; ASCII and big-endian PLY take uchar, uint8, uint16 or int");
        continue;
      }
      if (prop.is_list())
        return unsupported(path, where + " is a list; in ASCII and big-endian PLY only the face's vertex indices may be");
      if (!binary) continue;
      if (is_colour_name(prop.name) && prop.type == PlyType::float64)
        return unsupported(path, where + " is double; big-endian PLY colours must be integers or float");
      if (i == layout.vertex_element && (prop.name == "u" || prop.name == "v" || prop.name == "s" || prop.name == "t") &&
          prop.type != PlyType::float32 && prop.type != PlyType::float64)
        return unsupported(path, where + " is " + prop.type_name + "; big-endian texture coordinates must be float or double");
    }
  }
  return {};
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

// Whether an ASCII value reads as `type` the way OpenMesh's stream extraction will read it.
bool is_number(std::string_view t, PlyType type) {
  const char* const first = t.data() + (t.size() > 1 && t[0] == '+');  // from_chars takes no '+'
  const char* const last = t.data() + t.size();
  if (type == PlyType::float32 || type == PlyType::float64) {
    double v = 0;
    const auto [end, ec] = std::from_chars(first, last, v);
    // Doubles too: OpenMesh reads every coordinate into a 32-bit float, and a stream extraction
    // beyond its range fails (FMT-52).
    return ec == std::errc() && end == last && std::isfinite(v) && std::abs(v) <= std::numeric_limits<float>::max();
  }
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || end != last) return false;
  switch (type) {
    case PlyType::int8: return v >= INT8_MIN && v <= INT8_MAX;
    case PlyType::uint8: return v >= 0 && v <= UINT8_MAX;
    case PlyType::int16: return v >= INT16_MIN && v <= INT16_MAX;
    case PlyType::uint16: return v >= 0 && v <= UINT16_MAX;
    case PlyType::int32: return v >= INT32_MIN && v <= INT32_MAX;
    default: return v >= 0 && v <= UINT32_MAX;
  }
}

// Why a token is_number refused: a finite number beyond a float's range is named as such.
std::string number_problem(std::string_view t, const PlyProperty& property) {
  const bool floating = property.type == PlyType::float32 || property.type == PlyType::float64;
  double v = 0;
  const char* const first = t.data() + (t.size() > 1 && t[0] == '+');
  const auto [end, ec] = std::from_chars(first, t.data() + t.size(), v);
  if (floating && ec == std::errc() && end == t.data() + t.size() && std::isfinite(v))
    return "beyond ±3.4e38, the range of the 32-bit floats a mesh is kept in";
  return "not a finite " + property.type_name;
}

// Walks an ASCII body token by token and checks that it holds every row and list the header
// declares, so that OpenMesh's loops, which trust every count, stay within the file.
Status check_ascii_ply_extent(const PlyHeader& header, const PlyMeshLayout& layout, std::span<const std::byte> file,
                              const std::filesystem::path& path) {
  const char* const begin = reinterpret_cast<const char*>(file.data());
  const char* p = begin + header.body_offset;
  const char* const end = begin + file.size();
  const auto token = [&]() -> std::string_view {
    while (p < end && is_space(*p)) ++p;
    const char* start = p;
    while (p < end && !is_space(*p)) ++p;
    return {start, static_cast<std::size_t>(p - start)};
  };
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const PlyElement& e = header.elements[i];
    if (e.properties.empty()) {
      if (e.count > file.size())
        return corrupt(path, "element '" + e.name + "' declares " + std::to_string(e.count) +
                                 " rows without properties, more than the file's size");
      continue;
    }
    const bool is_face = layout.face_element && i == *layout.face_element;
    for (std::uint64_t row = 0; row < e.count; ++row) {
      const auto truncated = [&] {
        return corrupt(path, "element '" + e.name + "' row " + std::to_string(row) +
                                 " ends early: the file is truncated (byte offset " + std::to_string(p - begin) + ")");
      };
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const std::string_view t = token();
        if (t.empty()) return truncated();
        if (!e.properties[k].is_list()) {
          if (!is_number(t, e.properties[k].type))
            return corrupt(path, "element '" + e.name + "' row " + std::to_string(row) + ": property '" +
                                     e.properties[k].name + "' is '" + std::string(t) + "', " +
                                     number_problem(t, e.properties[k]) + " (byte offset " +
                                     std::to_string(t.data() - begin) + ")");
          continue;
        }
        std::uint64_t n = 0;
        const auto [last, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
        if (ec != std::errc() || last != t.data() + t.size())
          return corrupt(path, "element '" + e.name + "' row " + std::to_string(row) + ": list length '" +
                                   std::string(t) + "' is not a count (byte offset " +
                                   std::to_string(t.data() - begin) + ")");
        if (is_face && k == layout.vertex_indices && n < 3)
          return corrupt(path, "face " + std::to_string(row) + " has " + std::to_string(n) +
                                   " vertices; a face needs at least 3 (byte offset " + std::to_string(t.data() - begin) +
                                   ")");
        for (std::uint64_t j = 0; j < n; ++j) {
          const std::string_view entry = token();
          if (entry.empty()) return truncated();
          if (!is_number(entry, e.properties[k].type))
            return corrupt(path, "element '" + e.name + "' row " + std::to_string(row) + ": list '" +
                                     e.properties[k].name + "' holds '" + std::string(entry) + "', not a " +
                                     e.properties[k].type_name + " (byte offset " +
                                     std::to_string(entry.data() - begin) + ")");
        }
      }
    }
  }
  return {};
}

// OpenMesh's OBJ reader asserts (aborts) on a face corner without a vertex index, reads stale
// indices after a malformed one, and silently drops a vertex line it cannot parse, shifting
// every later index. So every `v` and `f` line is checked here first, the way OpenMesh
// tokenises them; returns the number of vertices.
Result<std::uint64_t> check_obj(std::span<const std::byte> file, const std::filesystem::path& path) {
  const std::string_view text(reinterpret_cast<const char*>(file.data()), file.size());
  std::uint64_t vertices = 0, faces = 0;
  std::size_t line_number = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t newline = text.find('\n', pos);
    if (newline == std::string_view::npos) newline = text.size();
    const std::string_view line = text.substr(pos, newline - pos);
    pos = newline + 1;
    ++line_number;
    std::vector<std::string_view> tokens;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && is_space(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !is_space(line[i])) ++i;
      if (i > start) tokens.push_back(line.substr(start, i - start));
    }
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string where = "line " + std::to_string(line_number) + ": ";
    if (tokens[0] == "v") {
      if (tokens.size() < 4 || !is_number(tokens[1], PlyType::float32) || !is_number(tokens[2], PlyType::float32) ||
          !is_number(tokens[3], PlyType::float32))
        return corrupt(path, where + "vertex " + std::to_string(vertices) + " does not start with three finite numbers");
      ++vertices;
    } else if (tokens[0] == "f") {
      if (tokens.size() < 4)
        return corrupt(path, where + "face " + std::to_string(faces) + " has " + std::to_string(tokens.size() - 1) +
                                 " vertices; a face needs at least 3");
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        std::size_t component = 0;
        for (std::size_t start = 0;; ++component) {
          const std::size_t slash = std::min(tokens[k].find('/', start), tokens[k].size());
          const std::string_view part = tokens[k].substr(start, slash - start);
          const bool ok = component < 3 && (part.empty() ? component > 0 : is_number(part, PlyType::int32));
          if (!ok)
            return corrupt(path, where + "face " + std::to_string(faces) + " has a malformed corner '" +
                                     std::string(tokens[k]) + "' (expected v, v/t, v//n or v/t/n)");
          if (slash == tokens[k].size()) break;
          start = slash + 1;
        }
      }
      ++faces;
    }
  }
  return vertices;
}

// Turns every `mtllib` line into a comment, in place.
void blank_material_libraries(std::string& text) {
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t start = pos;
    while (start < text.size() && (text[start] == ' ' || text[start] == '\t')) ++start;
    if (text.compare(start, 6, "mtllib") == 0 && (start + 6 == text.size() || is_space(text[start + 6])))
      text[start] = '#';
    const std::size_t newline = text.find('\n', pos);
    pos = newline == std::string::npos ? text.size() : newline + 1;
  }
}

}  // namespace

Result<model::MeshData> read_ply(const std::filesystem::path& path) {
  PlyHeader header;
  PlyMeshLayout layout;
  {
    auto file = load_file(path);
    if (!file) return file.error();
    auto parsed = parse_ply_header(file->bytes(), path);
    if (!parsed) return parsed.error();
    if (parsed->encoding == PlyEncoding::binary_little_endian) return decode_binary_ply(*parsed, file->bytes(), path);

    header = std::move(*parsed);
    auto found = ply_mesh_layout(header, path);
    if (!found) return found.error();
    layout = *found;
    if (header.encoding == PlyEncoding::ascii) SM_TRY(check_ascii_ply_extent(header, layout, file->bytes(), path));
    else SM_TRY(check_binary_ply_extent(header, file->bytes(), path));
    SM_TRY(check_openmesh_can_read(header, layout, path));
  }  // the buffer is freed before OpenMesh reads the file again through its stream
  const Expectation expected{true, header.elements[layout.vertex_element].count,
                             layout.face_element ? header.elements[*layout.face_element].count : 0};
  auto in = InputStream::open(path);
  if (!in) return in.error();
  return read_with_openmesh(**in, path, "ply", expected);
}

Result<model::MeshData> read_obj(const std::filesystem::path& path) {
  auto file = read_file(path);
  if (!file) return file.error();
  if (const std::size_t nul = file->find('\0'); nul != std::string::npos)
    return corrupt(path, "byte " + std::to_string(nul) + " is NUL: the file is binary, not an OBJ (a text format)");
  auto counted = check_obj(std::as_bytes(std::span(*file)), path);
  if (!counted) return counted.error();
  if (*counted == 0) return corrupt(path, "the file holds no vertex line ('v x y z'): it is empty or not an OBJ");
  // OpenMesh would open a `mtllib` file itself, by a path the OBJ chooses (a FIFO, /dev/zero):
  // materials carry nothing scenemark imports (FMT-71), so those lines become comments.
  blank_material_libraries(*file);
  MemoryBuffer buffer{std::span<char>(file->data(), file->size())};
  std::istream in(&buffer);
  return read_with_openmesh(in, path, "obj", Expectation{false, *counted, std::nullopt});
}

Result<model::MeshData> read_mesh(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".ply") return read_ply(path);
  if (extension == ".obj") return read_obj(path);
  return Error(ErrorCode::unsupported, "cannot read the mesh " + path.string() + ": unknown extension '" +
                                           path.extension().string() + "' (expected .ply or .obj)");
}

Status write_ply(const std::filesystem::path& path, const model::Mesh& mesh, std::span<const model::Rgb8> colors) {
  const std::size_t nv = mesh.vertex_count();
  if (!colors.empty() && colors.size() != nv)
    return Error(ErrorCode::invalid_argument, "cannot write " + path.string() + ": " + std::to_string(colors.size()) +
                                                  " colours for " + std::to_string(nv) + " vertices");
  if (nv > 0x7FFFFFFFull)
    return Error(ErrorCode::unsupported, "cannot write " + path.string() + ": more than 2^31 - 1 vertices for int indices");
  const std::span<const model::Rgb8> rgb = colors.empty() ? mesh.colors() : colors;
  const bool with_colors = !rgb.empty();
  const bool with_normals = mesh.has_normals();

  std::string header = "ply\nformat binary_little_endian 1.0\ncomment scenemark\nelement vertex " + std::to_string(nv) +
                       "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  if (with_colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header += "element face " + std::to_string(mesh.face_count()) + "\nproperty list uchar int vertex_indices\nend_header\n";

  return write_atomically(path, [&](int fd) -> Status {
    BufferedWriter out(fd, path.string());
    out.append(std::as_bytes(std::span(header)));
    const std::size_t stride = 12 + (with_normals ? 12 : 0) + (with_colors ? 3 : 0);
    const auto positions = mesh.positions();
    const auto normals = mesh.normals();
    for (std::size_t i = 0; i < nv; ++i) {
      std::byte* row = out.next(stride);
      std::memcpy(row, positions[i].data(), 12);
      if (with_normals) std::memcpy(row + 12, normals[i].data(), 12);
      if (with_colors) std::memcpy(row + (with_normals ? 24 : 12), rgb[i].data(), 3);
    }
    write_ply_faces(out, mesh);
    return out.finish();
  });
}

}  // namespace sm::format
