#include "format/ply_binary.hpp"

#include <algorithm>
#include <cstdio>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "format/buffered_writer.hpp"
#include "format/input_file.hpp"

namespace sm::format {

static_assert(std::endian::native == std::endian::little, "the binary PLY decoder assumes a little-endian host");

namespace {

// Real headers are a few hundred bytes; a longer one is not a PLY file.
constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;
constexpr std::uint64_t kMaxVertices = 0xFFFFFFFFull;  // vertex indices are 32-bit

Error corrupt(const std::filesystem::path& path, const std::string& what) {
  return Error(ErrorCode::corrupt_data, path.string() + ": " + what);
}

Error unsupported(const std::filesystem::path& path, const std::string& what) {
  return Error(ErrorCode::unsupported, path.string() + ": " + what);
}

std::string at_offset(std::size_t offset) { return " (byte offset " + std::to_string(offset) + ")"; }

std::optional<PlyType> parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::int8;
  if (s == "uchar" || s == "uint8") return PlyType::uint8;
  if (s == "short" || s == "int16") return PlyType::int16;
  if (s == "ushort" || s == "uint16") return PlyType::uint16;
  if (s == "int" || s == "int32") return PlyType::int32;
  if (s == "uint" || s == "uint32") return PlyType::uint32;
  if (s == "float" || s == "float32") return PlyType::float32;
  if (s == "double" || s == "float64") return PlyType::float64;
  return std::nullopt;
}

bool is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }
bool is_real(PlyType t) { return !is_integer(t); }

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

template <typename T, bool kBigEndian>
T load(const std::byte* p) {
  T value;
  if constexpr (kBigEndian && sizeof(T) > 1) {
    std::byte b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&value, b, sizeof(T));
  } else {
    std::memcpy(&value, p, sizeof(T));
  }
  return value;
}

// Integer properties of any width; the caller has checked that `type` is an integer type.
template <bool kBigEndian>
std::int64_t load_integer(const std::byte* p, PlyType type) {
  switch (type) {
    case PlyType::int8: return load<std::int8_t, kBigEndian>(p);
    case PlyType::uint8: return load<std::uint8_t, kBigEndian>(p);
    case PlyType::int16: return load<std::int16_t, kBigEndian>(p);
    case PlyType::uint16: return load<std::uint16_t, kBigEndian>(p);
    case PlyType::int32: return load<std::int32_t, kBigEndian>(p);
    case PlyType::uint32: return load<std::uint32_t, kBigEndian>(p);
    case PlyType::float32:
    case PlyType::float64: break;  // never asked for: list counts and indices are integer types
  }
  return 0;
}

// A double beyond float's range becomes an infinity (a plain cast would be undefined), which
// the finiteness check then reports.
float to_float(double v) {
  if (std::abs(v) > std::numeric_limits<float>::max()) return v > 0 ? std::numeric_limits<float>::infinity()
                                                                      : -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);
}

double load_real(const std::byte* p, PlyType type) {
  if (type == PlyType::float32) return load<float, false>(p);
  if (type == PlyType::float64) return load<double, false>(p);
  return static_cast<double>(load_integer<false>(p, type));
}

std::uint8_t colour_channel(const std::byte* p, PlyType type) {
  if (type == PlyType::uint8) return load<std::uint8_t, false>(p);
  if (is_real(type)) {
    const double v = load_real(p, type);  // [0, 1] by convention
    return static_cast<std::uint8_t>(std::isnan(v) ? 0.0 : std::clamp(std::round(v * 255.0), 0.0, 255.0));
  }
  return static_cast<std::uint8_t>(std::clamp<std::int64_t>(load_integer<false>(p, type), 0, 255));
}

bool has_lists(const PlyElement& e) {
  return std::any_of(e.properties.begin(), e.properties.end(), [](const PlyProperty& p) { return p.is_list(); });
}

std::string row_name(const PlyElement& e, std::uint64_t row) {
  return "element '" + e.name + "' row " + std::to_string(row);
}

// Steps over one property of row `row` of `e` at `pos`, checking a list's length against the
// bytes left.
template <bool kBigEndian>
Status skip_property(const PlyElement& e, const PlyProperty& p, std::uint64_t row, std::span<const std::byte> file,
                     std::size_t& pos, const std::filesystem::path& path) {
  const std::size_t end = file.size();
  if (!p.is_list()) {
    const std::size_t size = ply_type_size(p.type);
    if (end - pos < size) return corrupt(path, row_name(e, row) + " runs past the end of the file" + at_offset(pos));
    pos += size;
    return {};
  }
  const std::size_t count_size = ply_type_size(*p.count_type);
  if (end - pos < count_size) return corrupt(path, row_name(e, row) + " runs past the end of the file" + at_offset(pos));
  const std::int64_t n = load_integer<kBigEndian>(file.data() + pos, *p.count_type);
  if (n < 0)
    return corrupt(path, row_name(e, row) + " has a list '" + p.name + "' of negative length " + std::to_string(n) +
                             at_offset(pos));
  pos += count_size;
  const std::size_t entry = ply_type_size(p.type);
  if (static_cast<std::uint64_t>(n) > (end - pos) / entry)
    return corrupt(path, row_name(e, row) + " has a list '" + p.name + "' of " + std::to_string(n) +
                             " entries, more than the file holds" + at_offset(pos - count_size));
  pos += static_cast<std::size_t>(n) * entry;
  return {};
}

template <bool kBigEndian>
Status skip_row(const PlyElement& e, std::uint64_t row, std::span<const std::byte> file, std::size_t& pos,
                const std::filesystem::path& path) {
  for (const PlyProperty& p : e.properties) SM_TRY(skip_property<kBigEndian>(e, p, row, file, pos, path));
  return {};
}

template <bool kBigEndian>
Status skip_element(const PlyElement& e, std::span<const std::byte> file, std::size_t& pos,
                    const std::filesystem::path& path) {
  if (!has_lists(e)) {
    // The count was checked against the remaining bytes, so this cannot overflow.
    const std::uint64_t bytes = e.count * e.min_binary_row_bytes();
    if (bytes > file.size() - pos)
      return corrupt(path, "element '" + e.name + "' runs past the end of the file" + at_offset(pos));
    pos += static_cast<std::size_t>(bytes);
    return {};
  }
  for (std::uint64_t r = 0; r < e.count; ++r) SM_TRY(skip_row<kBigEndian>(e, r, file, pos, path));
  return {};
}

// The least bytes a row can take: for the face element, a list of three indices.
std::size_t min_row_bytes(const PlyElement& e, std::optional<std::size_t> index_list) {
  std::size_t bytes = e.min_binary_row_bytes();
  if (index_list) bytes += 3 * ply_type_size(e.properties[*index_list].type);
  return bytes;
}

// "A count larger than the file allows" is caught here, before anything is allocated for it.
Status check_count(const PlyElement& e, std::size_t min_row, std::size_t pos, std::size_t end,
                   const std::filesystem::path& path) {
  if (min_row == 0 || e.count <= (end - pos) / min_row) return {};
  return corrupt(path, "element '" + e.name + "' declares " + std::to_string(e.count) + " rows of at least " +
                           std::to_string(min_row) + " bytes, but only " + std::to_string(end - pos) +
                           " bytes follow" + at_offset(pos));
}

// ---- vertices ----

// The common layouts (ScanNet's float xyz + uchar rgba, ours): fixed rows, contiguous fields.
// Returns the largest |bit pattern| of the floats: above 0x7f7fffff means an inf or a nan.
template <bool kNormals, bool kColors>
std::uint32_t copy_vertices(const std::byte* base, std::size_t n, std::size_t stride, std::size_t ox,
                            std::size_t on, std::size_t oc, model::Vec3f* positions, model::Vec3f* normals,
                            model::Rgb8* colors) {
  std::uint32_t worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::byte* row = base + i * stride;
    std::uint32_t w[3];
    std::memcpy(w, row + ox, sizeof w);
    worst = std::max(worst, std::max(w[0] & 0x7fffffffu, std::max(w[1] & 0x7fffffffu, w[2] & 0x7fffffffu)));
    std::memcpy(positions[i].data(), w, sizeof w);
    if constexpr (kNormals) {
      std::uint32_t m[3];
      std::memcpy(m, row + on, sizeof m);
      worst = std::max(worst, std::max(m[0] & 0x7fffffffu, std::max(m[1] & 0x7fffffffu, m[2] & 0x7fffffffu)));
      std::memcpy(normals[i].data(), m, sizeof m);
    }
    if constexpr (kColors) std::memcpy(colors[i].data(), row + oc, 3);
  }
  return worst;
}

Status check_finite(const model::MeshData& out, std::size_t body, std::size_t stride, const std::filesystem::path& path) {
  for (std::size_t i = 0; i < out.positions.size(); ++i) {
    const bool position_ok = out.positions[i].allFinite();
    if (position_ok && (out.normals.empty() || out.normals[i].allFinite())) continue;
    return corrupt(path, "vertex " + std::to_string(i) + " has a non-finite " + (position_ok ? "normal" : "position") +
                             (stride ? at_offset(body + i * stride) : std::string()));
  }
  return {};
}

Status decode_vertices(const PlyElement& e, const PlyMeshLayout& layout, std::span<const std::byte> file,
                       std::size_t& pos, model::MeshData& out, const std::filesystem::path& path) {
  if (e.count > kMaxVertices)
    return unsupported(path, "element 'vertex' has " + std::to_string(e.count) + " rows, more than 2^32 - 1");
  const std::size_t n = static_cast<std::size_t>(e.count);
  const bool normals = layout.nx.has_value();
  const bool colors = layout.red.has_value();
  out.positions.resize(n);
  if (normals) out.normals.resize(n);
  if (colors) out.colors.resize(n);
  const std::size_t start = pos;

  if (!has_lists(e)) {
    std::vector<std::size_t> offset(e.properties.size());
    std::size_t stride = 0;
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      offset[p] = stride;
      stride += ply_type_size(e.properties[p].type);
    }
    const auto& props = e.properties;
    const auto packed_floats = [&](std::size_t a, std::size_t b, std::size_t c) {
      return props[a].type == PlyType::float32 && props[b].type == PlyType::float32 &&
             props[c].type == PlyType::float32 && offset[b] == offset[a] + 4 && offset[c] == offset[a] + 8;
    };
    const bool fast = packed_floats(layout.x, layout.y, layout.z) &&
                      (!normals || packed_floats(*layout.nx, *layout.ny, *layout.nz)) &&
                      (!colors || (props[*layout.red].type == PlyType::uint8 &&
                                   props[*layout.green].type == PlyType::uint8 &&
                                   props[*layout.blue].type == PlyType::uint8 &&
                                   offset[*layout.green] == offset[*layout.red] + 1 &&
                                   offset[*layout.blue] == offset[*layout.red] + 2));
    const std::byte* base = file.data() + pos;
    if (fast) {
      const std::size_t ox = offset[layout.x], on = normals ? offset[*layout.nx] : 0, oc = colors ? offset[*layout.red] : 0;
      using Copy = std::uint32_t (*)(const std::byte*, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t,
                                     model::Vec3f*, model::Vec3f*, model::Rgb8*);
      const Copy copy = normals ? (colors ? copy_vertices<true, true> : copy_vertices<true, false>)
                                : (colors ? copy_vertices<false, true> : copy_vertices<false, false>);
      const std::uint32_t worst = copy(base, n, stride, ox, on, oc, out.positions.data(),
                                       normals ? out.normals.data() : nullptr, colors ? out.colors.data() : nullptr);
      if (worst > 0x7f7fffffu) return check_finite(out, start, stride, path);
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const std::byte* row = base + i * stride;
        const auto real = [&](std::size_t p) { return to_float(load_real(row + offset[p], props[p].type)); };
        out.positions[i] = model::Vec3f(real(layout.x), real(layout.y), real(layout.z));
        if (normals) out.normals[i] = model::Vec3f(real(*layout.nx), real(*layout.ny), real(*layout.nz));
        if (colors)
          out.colors[i] = {colour_channel(row + offset[*layout.red], props[*layout.red].type),
                           colour_channel(row + offset[*layout.green], props[*layout.green].type),
                           colour_channel(row + offset[*layout.blue], props[*layout.blue].type)};
      }
      SM_TRY(check_finite(out, start, stride, path));
    }
    pos += n * stride;
    return {};
  }

  // Lists among the vertex properties: walk each row.
  for (std::size_t i = 0; i < n; ++i) {
    float xyz[3] = {0, 0, 0}, nxyz[3] = {0, 0, 0};
    model::Rgb8 rgb{0, 0, 0};
    const std::size_t row_start = pos;
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const PlyProperty& prop = e.properties[p];
      if (prop.is_list()) {
        SM_TRY(skip_property<false>(e, prop, i, file, pos, path));
        continue;
      }
      const std::size_t size = ply_type_size(prop.type);
      if (file.size() - pos < size) return corrupt(path, row_name(e, i) + " runs past the end of the file" + at_offset(pos));
      const std::byte* at = file.data() + pos;
      if (p == layout.x) xyz[0] = to_float(load_real(at, prop.type));
      else if (p == layout.y) xyz[1] = to_float(load_real(at, prop.type));
      else if (p == layout.z) xyz[2] = to_float(load_real(at, prop.type));
      else if (normals && p == *layout.nx) nxyz[0] = to_float(load_real(at, prop.type));
      else if (normals && p == *layout.ny) nxyz[1] = to_float(load_real(at, prop.type));
      else if (normals && p == *layout.nz) nxyz[2] = to_float(load_real(at, prop.type));
      else if (colors && p == *layout.red) rgb[0] = colour_channel(at, prop.type);
      else if (colors && p == *layout.green) rgb[1] = colour_channel(at, prop.type);
      else if (colors && p == *layout.blue) rgb[2] = colour_channel(at, prop.type);
      pos += size;
    }
    out.positions[i] = model::Vec3f(xyz[0], xyz[1], xyz[2]);
    if (normals) out.normals[i] = model::Vec3f(nxyz[0], nxyz[1], nxyz[2]);
    if (colors) out.colors[i] = rgb;
    if (!out.positions[i].allFinite() || (normals && !out.normals[i].allFinite()))
      return corrupt(path, "vertex " + std::to_string(i) + " has a non-finite " +
                               (out.positions[i].allFinite() ? "normal" : "position") + at_offset(row_start));
  }
  return {};
}

// ---- faces ----

Error bad_index(std::uint64_t face, std::int64_t index, std::uint64_t vertex_count, std::size_t offset,
                const std::filesystem::path& path) {
  return corrupt(path, "face " + std::to_string(face) + " names vertex " + std::to_string(index) + ", but the file has " +
                           std::to_string(vertex_count) + " vertices" + at_offset(offset));
}

// Triangles as `list uchar int|uint`, nothing else in the row: 13-byte rows copied in one loop.
// Returns false when a row is not a triangle (the caller falls back to the general walk).
bool copy_triangles(const std::byte* base, std::size_t n, model::Face* faces, std::uint32_t& max_index) {
  std::uint32_t worst = 0;
  unsigned not_three = 0;
  for (std::size_t f = 0; f < n; ++f) {
    const std::byte* row = base + f * 13;
    not_three |= static_cast<unsigned>(row[0]) ^ 3u;
    std::uint32_t v[3];
    std::memcpy(v, row + 1, sizeof v);
    worst = std::max(worst, std::max(v[0], std::max(v[1], v[2])));
    std::memcpy(faces[f].data(), v, sizeof v);
  }
  max_index = worst;
  return not_three == 0;
}

Status decode_faces(const PlyElement& e, const PlyMeshLayout& layout, std::uint64_t vertex_count,
                    std::span<const std::byte> file, std::size_t& pos, model::MeshData& out,
                    const std::filesystem::path& path) {
  const PlyProperty& list = e.properties[layout.vertex_indices];
  const std::size_t n = static_cast<std::size_t>(e.count);  // ≤ file size / 13, checked by the caller
  const std::size_t start = pos;

  if (e.properties.size() == 1 && *list.count_type == PlyType::uint8 &&
      (list.type == PlyType::int32 || list.type == PlyType::uint32)) {
    // Value-initialising first costs one extra write of the array; measured cheaper than appending.
    out.faces.resize(n);
    std::uint32_t max_index = 0;
    if (copy_triangles(file.data() + pos, n, out.faces.data(), max_index)) {
      if (max_index >= vertex_count) {
        for (std::size_t f = 0; f < n; ++f)
          for (const std::uint32_t v : out.faces[f])
            if (v >= vertex_count)
              return bad_index(f, list.type == PlyType::int32 ? std::int64_t{static_cast<std::int32_t>(v)} : v,
                               vertex_count, start + f * 13, path);
      }
      pos += n * 13;
      return {};
    }
    out.faces.clear();  // a polygon among the rows: take the general walk below
    out.faces.shrink_to_fit();
  }

  // General rows: other properties, polygons (split into fans), any integer types.
  // First pass: structure and the triangle count, so the faces are allocated once and exactly.
  std::size_t triangles = 0;
  std::size_t walk = pos;
  const std::size_t count_size = ply_type_size(*list.count_type);
  const std::size_t entry_size = ply_type_size(list.type);
  for (std::size_t f = 0; f < n; ++f) {
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const std::size_t before = walk;
      SM_TRY(skip_property<false>(e, e.properties[p], f, file, walk, path));
      if (p != layout.vertex_indices) continue;
      const std::int64_t corners = load_integer<false>(file.data() + before, *list.count_type);
      if (corners < 3)
        return corrupt(path, "face " + std::to_string(f) + " has " + std::to_string(corners) +
                                 " vertices; a face needs at least 3" + at_offset(before));
      for (std::size_t k = 0; k < static_cast<std::size_t>(corners); ++k) {
        const std::int64_t v = load_integer<false>(file.data() + before + count_size + k * entry_size, list.type);
        if (v < 0 || static_cast<std::uint64_t>(v) >= vertex_count) return bad_index(f, v, vertex_count, before, path);
      }
      triangles += static_cast<std::size_t>(corners) - 2;
    }
  }
  out.faces.resize(triangles);
  std::size_t t = 0;
  for (std::size_t f = 0; f < n; ++f) {
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const PlyProperty& prop = e.properties[p];
      if (p != layout.vertex_indices) {
        SM_TRY(skip_property<false>(e, prop, f, file, pos, path));
        continue;
      }
      const auto corners = static_cast<std::size_t>(load_integer<false>(file.data() + pos, *list.count_type));
      pos += count_size;
      std::uint32_t first = 0, previous = 0;
      for (std::size_t k = 0; k < corners; ++k, pos += entry_size) {
        const auto index = static_cast<std::uint32_t>(load_integer<false>(file.data() + pos, list.type));  // checked above
        if (k == 0) first = index;
        else if (k >= 2) out.faces[t++] = {first, previous, index};
        previous = index;
      }
    }
  }
  return {};
}

}  // namespace

std::size_t ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::int8:
    case PlyType::uint8: return 1;
    case PlyType::int16:
    case PlyType::uint16: return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 1;
}

std::optional<std::size_t> PlyElement::find(std::string_view property) const {
  for (std::size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == property) return i;
  return std::nullopt;
}

std::size_t PlyElement::min_binary_row_bytes() const {
  std::size_t bytes = 0;
  for (const PlyProperty& p : properties) bytes += ply_type_size(p.is_list() ? *p.count_type : p.type);
  return bytes;
}

std::optional<std::size_t> PlyHeader::find(std::string_view element) const {
  for (std::size_t i = 0; i < elements.size(); ++i)
    if (elements[i].name == element) return i;
  return std::nullopt;
}

Result<FileBytes> load_file(const std::filesystem::path& path) {
  auto input = InputFile::open(path);
  if (!input) return input.error();
  FileBytes file;
  file.storage_.resize(input->size());
  SM_TRY(input->read_into(reinterpret_cast<char*>(file.storage_.data()), file.storage_.size()));
  return file;
}

Result<PlyHeader> parse_ply_header(std::span<const std::byte> file, const std::filesystem::path& path) {
  const std::string_view text(reinterpret_cast<const char*>(file.data()), std::min(file.size(), kMaxHeaderBytes));
  PlyHeader header;
  bool have_format = false;
  std::size_t pos = 0;
  for (std::size_t line_number = 1;; ++line_number) {
    const std::size_t newline = text.find('\n', pos);
    if (newline == std::string_view::npos)
      return corrupt(path, file.size() > kMaxHeaderBytes ? "no end_header line within the first 1 MiB"
                                                         : "the file ends inside the PLY header (no end_header line)");
    std::string_view line = text.substr(pos, newline - pos);
    pos = newline + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto bad = [&](const std::string& what) {
      return corrupt(path, "header line " + std::to_string(line_number) + ": " + what);
    };
    // A header is text. Control characters are refused: OpenMesh splits header words at any
    // isspace() character (\v, \f …) where this parser sees one word, so the two would read
    // different elements and counts (a fuzzed "element element\v…" made OpenMesh allocate
    // without bound).
    for (std::size_t column = 0; column < line.size(); ++column)
      if (const auto c = static_cast<unsigned char>(line[column]); (c < 0x20 && c != '\t') || c == 0x7f) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", c);
        return bad("control character " + std::string(code) + " at column " + std::to_string(column + 1));
      }
    if (line_number == 1) {
      if (line != "ply") return corrupt(path, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    const std::vector<std::string_view> t = split(line);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (have_format || t.size() != 3) return bad("expected one 'format <encoding> 1.0' line");
      if (t[1] == "ascii") header.encoding = PlyEncoding::ascii;
      else if (t[1] == "binary_little_endian") header.encoding = PlyEncoding::binary_little_endian;
      else if (t[1] == "binary_big_endian") header.encoding = PlyEncoding::binary_big_endian;
      else return bad("unknown encoding '" + std::string(t[1]) + "'");
      if (t[2] != "1.0" && t[2] != "1") return bad("unknown PLY version '" + std::string(t[2]) + "'");
      have_format = true;
      continue;
    }
    if (!have_format) return bad("expected the format line before '" + std::string(t[0]) + "'");
    if (t[0] == "element") {
      if (t.size() != 3) return bad("expected 'element <name> <count>'");
      std::uint64_t count = 0;
      const auto [end, ec] = std::from_chars(t[2].data(), t[2].data() + t[2].size(), count);
      if (ec != std::errc() || end != t[2].data() + t[2].size())
        return bad("element '" + std::string(t[1]) + "' has count '" + std::string(t[2]) + "', not a number of rows");
      if (header.find(t[1])) return bad("element '" + std::string(t[1]) + "' is declared twice");
      header.elements.push_back({std::string(t[1]), count, {}});
      continue;
    }
    if (t[0] == "property") {
      if (header.elements.empty()) return bad("property before any element");
      PlyElement& element = header.elements.back();
      PlyProperty property;
      if (t.size() >= 2 && t[1] == "list") {
        if (t.size() != 5) return bad("expected 'property list <count type> <entry type> <name>'");
        const auto count_type = parse_type(t[2]);
        const auto entry_type = parse_type(t[3]);
        if (!count_type || !is_integer(*count_type)) return bad("list count type '" + std::string(t[2]) + "' is not an integer type");
        if (!entry_type) return bad("unknown type '" + std::string(t[3]) + "'");
        property = {std::string(t[4]), *entry_type, std::string(t[3]), count_type, std::string(t[2])};
      } else {
        if (t.size() != 3) return bad("expected 'property <type> <name>'");
        const auto type = parse_type(t[1]);
        if (!type) return bad("unknown type '" + std::string(t[1]) + "'");
        property = {std::string(t[2]), *type, std::string(t[1]), std::nullopt, {}};
      }
      if (element.find(property.name))
        return bad("element '" + element.name + "' declares property '" + property.name + "' twice");
      element.properties.push_back(std::move(property));
      continue;
    }
    if (t[0] == "end_header") {
      if (t.size() != 1) return bad("unexpected text after end_header");
      header.body_offset = pos;
      return header;
    }
    return bad("unknown keyword '" + std::string(t[0]) + "'");
  }
}

Result<PlyMeshLayout> ply_mesh_layout(const PlyHeader& header, const std::filesystem::path& path) {
  PlyMeshLayout layout;
  const auto vertex = header.find("vertex");
  if (!vertex) return corrupt(path, "the PLY header declares no 'vertex' element");
  layout.vertex_element = *vertex;
  const PlyElement& v = header.elements[*vertex];

  const auto scalar = [&](std::string_view name, bool real_only) -> Result<std::optional<std::size_t>> {
    const auto p = v.find(name);
    if (!p) return std::optional<std::size_t>();
    const PlyProperty& prop = v.properties[*p];
    if (prop.is_list()) return unsupported(path, "vertex property '" + prop.name + "' is a list");
    if (real_only && !is_real(prop.type))
      return unsupported(path, "vertex property '" + prop.name + "' is " + prop.type_name + "; it must be float or double");
    return p;
  };
  // All of a group or none of it; `aliases` are other spellings (diffuse_red…).
  const auto group = [&](std::array<std::string_view, 3> names, std::array<std::string_view, 3> aliases,
                         bool real_only) -> Result<std::array<std::optional<std::size_t>, 3>> {
    std::array<std::optional<std::size_t>, 3> found;
    for (int k = 0; k < 3; ++k) {
      auto p = scalar(names[k], real_only);
      if (!p) return p.error();
      if (!*p && !aliases[k].empty()) {
        p = scalar(aliases[k], real_only);
        if (!p) return p.error();
      }
      found[k] = *p;
    }
    const int present = int(found[0].has_value()) + int(found[1].has_value()) + int(found[2].has_value());
    if (present != 0 && present != 3)
      return corrupt(path, "the vertex element has only some of the properties " + std::string(names[0]) + ", " +
                               std::string(names[1]) + ", " + std::string(names[2]));
    return found;
  };

  auto xyz = group({"x", "y", "z"}, {"", "", ""}, true);
  if (!xyz) return xyz.error();
  if (!(*xyz)[0]) return corrupt(path, "the vertex element has no x, y, z properties");
  layout.x = *(*xyz)[0];
  layout.y = *(*xyz)[1];
  layout.z = *(*xyz)[2];
  auto n = group({"nx", "ny", "nz"}, {"", "", ""}, true);
  if (!n) return n.error();
  layout.nx = (*n)[0], layout.ny = (*n)[1], layout.nz = (*n)[2];
  auto rgb = group({"red", "green", "blue"}, {"diffuse_red", "diffuse_green", "diffuse_blue"}, false);
  if (!rgb) return rgb.error();
  layout.red = (*rgb)[0], layout.green = (*rgb)[1], layout.blue = (*rgb)[2];

  layout.face_element = header.find("face");
  if (layout.face_element) {
    const PlyElement& f = header.elements[*layout.face_element];
    auto list = f.find("vertex_indices");
    if (!list) list = f.find("vertex_index");
    if (!list) return corrupt(path, "the face element has no 'vertex_indices' list");
    const PlyProperty& prop = f.properties[*list];
    if (!prop.is_list() || !is_integer(prop.type))
      return corrupt(path, "face property '" + prop.name + "' must be a list of integers");
    layout.vertex_indices = *list;
  }
  return layout;
}

Result<model::MeshData> decode_binary_ply(const PlyHeader& header, std::span<const std::byte> file,
                                          const std::filesystem::path& path) {
  if (header.encoding != PlyEncoding::binary_little_endian)
    return Error(ErrorCode::invalid_argument, path.string() + ": decode_binary_ply reads binary little-endian bodies only");
  auto layout = ply_mesh_layout(header, path);
  if (!layout) return layout.error();
  const std::uint64_t vertex_count = header.elements[layout->vertex_element].count;

  model::MeshData out;
  std::size_t pos = header.body_offset;
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const PlyElement& e = header.elements[i];
    const bool is_face = layout->face_element && i == *layout->face_element;
    SM_TRY(check_count(e, min_row_bytes(e, is_face ? layout->vertex_indices : std::optional<std::size_t>()), pos,
                       file.size(), path));
    if (i == layout->vertex_element) SM_TRY(decode_vertices(e, *layout, file, pos, out, path));
    else if (is_face) SM_TRY(decode_faces(e, *layout, vertex_count, file, pos, out, path));
    else SM_TRY(skip_element<false>(e, file, pos, path));
  }
  return out;
}

Status check_binary_ply_extent(const PlyHeader& header, std::span<const std::byte> file,
                               const std::filesystem::path& path) {
  if (header.encoding == PlyEncoding::ascii)
    return Error(ErrorCode::invalid_argument, path.string() + ": check_binary_ply_extent reads binary bodies only");
  const bool big = header.encoding == PlyEncoding::binary_big_endian;
  std::size_t pos = header.body_offset;
  for (const PlyElement& e : header.elements) {
    SM_TRY(check_count(e, e.min_binary_row_bytes(), pos, file.size(), path));
    SM_TRY(big ? skip_element<true>(e, file, pos, path) : skip_element<false>(e, file, pos, path));
  }
  return {};
}

void write_ply_faces(BufferedWriter& out, const model::Mesh& mesh) {
  for (const model::Face& f : mesh.faces()) {
    std::byte* row = out.next(13);
    row[0] = std::byte{3};
    std::memcpy(row + 1, f.data(), 12);
  }
}

}  // namespace sm::format
