#include "format/labelled_ply.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <string>

#include "format/atomic_file.hpp"
#include "format/buffered_writer.hpp"
#include "format/ply_binary.hpp"

namespace sm::format {

namespace {

Error corrupt(const std::filesystem::path& path, const std::string& what) {
  return Error(ErrorCode::corrupt_data, path.string() + ": " + what);
}

bool is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }

// A little-endian integer of `type` at `p` (the caller checked the bytes are there).
std::int64_t load_integer(const std::byte* p, PlyType type) {
  switch (type) {
    case PlyType::int8: return static_cast<std::int8_t>(p[0]);
    case PlyType::uint8: return static_cast<std::uint8_t>(p[0]);
    case PlyType::int16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case PlyType::uint16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case PlyType::int32: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case PlyType::uint32: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case PlyType::float32:
    case PlyType::float64: break;
  }
  return 0;
}

Result<std::uint32_t> as_label(std::int64_t v, std::uint64_t vertex, const std::string& where,
                               const std::filesystem::path& path) {
  if (v < 0 || v > std::numeric_limits<std::uint32_t>::max())
    return corrupt(path, "vertex " + std::to_string(vertex) + " has the label " + std::to_string(v) +
                             ", not a label id 0 … 2^32 - 1 (" + where + ")");
  return static_cast<std::uint32_t>(v);
}

Result<std::vector<std::uint32_t>> read_binary(const PlyHeader& header, std::size_t vertex_element, std::size_t label,
                                               std::span<const std::byte> file, const std::filesystem::path& path) {
  std::size_t pos = header.body_offset;
  const auto ends_early = [&](const PlyElement& e, std::uint64_t row, const PlyProperty& p) {
    return corrupt(path, "the body ends early, in " + e.name + " " + std::to_string(row) + ", property '" + p.name +
                             "' (byte offset " + std::to_string(pos) + ")");
  };
  std::vector<std::uint32_t> labels;
  for (std::size_t e = 0; e <= vertex_element; ++e) {
    const PlyElement& element = header.elements[e];
    const bool is_vertex = e == vertex_element;
    // Rows cost at least this much: the count cannot outrun the file (bounds the allocation).
    const std::size_t min_row = std::max<std::size_t>(element.min_binary_row_bytes(), 1);
    if (element.count > (file.size() - pos) / min_row)
      return corrupt(path, "element '" + element.name + "' declares " + std::to_string(element.count) +
                               " rows, more than the rest of the file can hold (byte offset " + std::to_string(pos) + ")");
    const auto n = static_cast<std::size_t>(element.count);
    if (is_vertex) labels.resize(n);
    const bool fixed = std::none_of(element.properties.begin(), element.properties.end(), [](const PlyProperty& p) { return p.is_list(); });
    if (fixed) {  // every row has min_row bytes, and the check above showed they are all there
      if (is_vertex) {
        std::size_t offset = 0;
        for (std::size_t p = 0; p < label; ++p) offset += ply_type_size(element.properties[p].type);
        const PlyType type = element.properties[label].type;
        for (std::size_t row = 0; row < n; ++row) {
          const std::int64_t v = load_integer(file.data() + pos + row * min_row + offset, type);
          if (v < 0 || v > std::numeric_limits<std::uint32_t>::max()) {
            auto bad = as_label(v, row, "byte offset " + std::to_string(pos + row * min_row + offset), path);
            return bad.error();
          }
          labels[row] = static_cast<std::uint32_t>(v);
        }
      }
      pos += n * min_row;
      continue;
    }
    for (std::uint64_t row = 0; row < element.count; ++row)
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& prop = element.properties[p];
        if (prop.is_list()) {
          const std::size_t count_size = ply_type_size(*prop.count_type);
          if (file.size() - pos < count_size) return ends_early(element, row, prop);
          const std::int64_t entries = load_integer(file.data() + pos, *prop.count_type);
          pos += count_size;
          if (entries < 0) return corrupt(path, "a negative list length (byte offset " + std::to_string(pos) + ")");
          const std::size_t entry = ply_type_size(prop.type);
          if (static_cast<std::uint64_t>(entries) > (file.size() - pos) / entry) return ends_early(element, row, prop);
          pos += static_cast<std::size_t>(entries) * entry;
          continue;
        }
        const std::size_t size = ply_type_size(prop.type);
        if (file.size() - pos < size) return ends_early(element, row, prop);
        if (is_vertex && p == label) {
          auto v = as_label(load_integer(file.data() + pos, prop.type), row, "byte offset " + std::to_string(pos), path);
          if (!v) return v.error();
          labels[row] = *v;
        }
        pos += size;
      }
  }
  return labels;
}

Result<std::vector<std::uint32_t>> read_ascii(const PlyHeader& header, std::size_t vertex_element, std::size_t label,
                                              std::span<const std::byte> file, const std::filesystem::path& path) {
  const std::string_view text(reinterpret_cast<const char*>(file.data()) + header.body_offset, file.size() - header.body_offset);
  std::size_t pos = 0, line = 1;
  const auto next = [&](std::string_view& token) {
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\r' || text[pos] == '\n'))
      line += text[pos++] == '\n';
    const std::size_t start = pos;
    while (pos < text.size() && !(text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\r' || text[pos] == '\n')) ++pos;
    token = text.substr(start, pos - start);
    return !token.empty();
  };
  const auto integer = [](std::string_view t, std::int64_t& v) {
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && end == t.data() + t.size();
  };
  std::vector<std::uint32_t> labels;
  for (std::size_t e = 0; e <= vertex_element; ++e) {
    const PlyElement& element = header.elements[e];
    const bool is_vertex = e == vertex_element;
    if (element.count > text.size() / 2 + 1)
      return corrupt(path, "element '" + element.name + "' declares more rows than the body can hold");
    if (is_vertex) labels.resize(static_cast<std::size_t>(element.count));
    for (std::uint64_t row = 0; row < element.count; ++row)
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& prop = element.properties[p];
        const std::string what = element.name + " " + std::to_string(row) + ", property '" + prop.name + "'";
        std::string_view token;
        if (!next(token)) return corrupt(path, "the body ends early, in " + what + " (body line " + std::to_string(line) + ")");
        std::int64_t n = 0;
        if (prop.is_list()) {
          if (!integer(token, n) || n < 0 || static_cast<std::uint64_t>(n) > text.size())
            return corrupt(path, what + " has the list length '" + std::string(token) + "' (body line " + std::to_string(line) + ")");
          for (std::int64_t k = 0; k < n; ++k)
            if (!next(token)) return corrupt(path, "the body ends early, in " + what + " (body line " + std::to_string(line) + ")");
          continue;
        }
        if (!(is_vertex && p == label)) continue;
        if (!integer(token, n))
          return corrupt(path, "vertex " + std::to_string(row) + " has the label '" + std::string(token) +
                                   "', not an integer (body line " + std::to_string(line) + ")");
        auto v = as_label(n, row, "body line " + std::to_string(line), path);
        if (!v) return v.error();
        labels[row] = *v;
      }
  }
  return labels;
}

}  // namespace

Result<std::vector<std::uint32_t>> read_ply_vertex_labels(const std::filesystem::path& path, std::string_view property) {
  auto file = load_file(path);
  if (!file) return file.error();
  auto header = parse_ply_header(file->bytes(), path);
  if (!header) return header.error();
  const auto vertex = header->find("vertex");
  if (!vertex) return corrupt(path, "there is no vertex element");
  const PlyElement& element = header->elements[*vertex];
  const auto label = element.find(property);
  if (!label) return corrupt(path, "the vertex element has no property '" + std::string(property) + "'");
  const PlyProperty& prop = element.properties[*label];
  if (prop.is_list() || !is_integer(prop.type))
    return corrupt(path, "the vertex property '" + std::string(property) + "' is " +
                             (prop.is_list() ? "a list" : prop.type_name) + ", not an integer");
  switch (header->encoding) {
    case PlyEncoding::binary_little_endian: return read_binary(*header, *vertex, *label, file->bytes(), path);
    case PlyEncoding::ascii: return read_ascii(*header, *vertex, *label, file->bytes(), path);
    case PlyEncoding::binary_big_endian: break;
  }
  return Error(ErrorCode::unsupported, path.string() + ": labels are read from ASCII or little-endian PLY, not big-endian");
}

Status write_labelled_ply(const std::filesystem::path& path, const model::Mesh& mesh, std::span<const model::Rgb8> colors,
                          std::span<const std::uint32_t> labels, const LabelledPlyOptions& options) {
  const std::size_t nv = mesh.vertex_count();
  if (colors.size() != nv || labels.size() != nv)
    return Error(ErrorCode::invalid_argument, "cannot write " + path.string() + ": colours and labels must number the vertices");
  const bool wide = options.label_type == PlyLabelType::uint32;
  for (std::size_t v = 0; v < nv && !wide; ++v)
    if (labels[v] > 0xFFFF)
      return Error(ErrorCode::invalid_argument, "cannot write " + path.string() + ": vertex " + std::to_string(v) +
                                                    " has the label " + std::to_string(labels[v]) + ", beyond ushort");
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment scenemark\nelement vertex " + std::to_string(nv) +
                       "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                       "property uchar blue\n";
  if (options.alpha) header += "property uchar alpha\n";
  header += wide ? "property uint label\n" : "property ushort label\n";
  header += "element face " + std::to_string(mesh.face_count()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const std::size_t stride = 12 + 3 + (options.alpha ? 1 : 0) + (wide ? 4 : 2);
  const auto positions = mesh.positions();
  return write_atomically(path, [&](int fd) -> Status {
    BufferedWriter out(fd, path.string());
    out.append(std::as_bytes(std::span(header)));
    for (std::size_t v = 0; v < nv; ++v) {
      std::byte* row = out.next(stride);
      std::memcpy(row, positions[v].data(), 12);
      std::memcpy(row + 12, colors[v].data(), 3);
      std::byte* tail = row + 15;
      if (options.alpha) *tail++ = std::byte{255};
      if (wide) std::memcpy(tail, &labels[v], 4);
      else {
        const auto l = static_cast<std::uint16_t>(labels[v]);
        std::memcpy(tail, &l, 2);
      }
    }
    write_ply_faces(out, mesh);
    return out.finish();
  });
}

}  // namespace sm::format
