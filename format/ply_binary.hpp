#pragma once
// PLY headers, and the fast reader for binary little-endian bodies: the layout of ScanNet scans
// and of every mesh this project writes, so the one that must cost close to a plain read.
// ASCII and big-endian bodies go to OpenMesh (mesh_io.cpp), but only after the header parser and
// the extent checks here vouched for them: OpenMesh trusts the counts of a header and loops
// without end on some malformed ones.
//
// Every count and index is checked against the bytes that are really there before it is used,
// so a damaged or hostile file costs at most an allocation proportional to its size.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.hpp"
#include "model/huge_allocator.hpp"
#include "model/mesh.hpp"

namespace sm::format {

class BufferedWriter;

enum class PlyType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::size_t ply_type_size(PlyType type);

enum class PlyEncoding : std::uint8_t { ascii, binary_little_endian, binary_big_endian };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::uint8;        // of the value, or of each entry of a list
  std::string type_name;                 // as spelled in the file ("float", "float32", …)
  std::optional<PlyType> count_type;     // set for `property list <count> <entry> <name>`
  std::string count_type_name;
  bool is_list() const { return count_type.has_value(); }
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;  // at most 2^32 - 1 (checked by the parser)
  std::vector<PlyProperty> properties;

  // Index of the property called `name`, if any.
  std::optional<std::size_t> find(std::string_view property) const;
  // Bytes of one binary row whose lists are all empty: the least any row can take.
  std::size_t min_binary_row_bytes() const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // first byte after the `end_header` line

  std::optional<std::size_t> find(std::string_view element) const;
};

// Where the mesh lives in a header: the vertex and face elements and the properties that carry
// positions, normals, colours and vertex indices. Positions and normals are float or double;
// colours any scalar type (floats scaled from [0, 1]); indices of integer type.
struct PlyMeshLayout {
  std::size_t vertex_element = 0;
  std::optional<std::size_t> face_element;  // absent for a point cloud
  std::size_t x = 0, y = 0, z = 0;          // property indices within the vertex element
  std::optional<std::size_t> nx, ny, nz;    // all three or none
  std::optional<std::size_t> red, green, blue;
  std::size_t vertex_indices = 0;           // list property within the face element
};

// A whole file in one huge-page buffer, left uninitialised until the read fills it.
class FileBytes {
 public:
  std::span<const std::byte> bytes() const { return {reinterpret_cast<const std::byte*>(storage_.data()), storage_.size()}; }

 private:
  struct Raw {
    Raw() {}  // NOLINT: deliberately leaves the byte uninitialised, the read overwrites it
    std::byte value;
  };
  model::HugeVector<Raw> storage_;
  friend Result<FileBytes> load_file(const std::filesystem::path& path);
};

// Reads the whole file with one bulk read; the error names the path.
Result<FileBytes> load_file(const std::filesystem::path& path);

// Parses the header at the start of `file`. The error (corrupt_data) names `path` and the line.
Result<PlyHeader> parse_ply_header(std::span<const std::byte> file, const std::filesystem::path& path);

// Finds the mesh in a header; unsupported layouts are errors naming `path` and the property.
Result<PlyMeshLayout> ply_mesh_layout(const PlyHeader& header, const std::filesystem::path& path);

// Decodes a binary little-endian body. Polygons are split into triangle fans (a face of n
// vertices becomes n - 2 triangles, in order); alpha and unknown properties and elements are
// skipped. A truncated body, a count the file cannot hold, a polygon of fewer than 3 vertices,
// an index ≥ #V or a non-finite coordinate is a corrupt_data error naming `path`, the element
// and row, and the byte offset.
Result<model::MeshData> decode_binary_ply(const PlyHeader& header, std::span<const std::byte> file,
                                          const std::filesystem::path& path);

// Walks a binary body of either byte order and checks that it holds every row and list the
// header declares, without decoding values (the guard in front of OpenMesh's big-endian reader).
Status check_binary_ply_extent(const PlyHeader& header, std::span<const std::byte> file,
                               const std::filesystem::path& path);

// Writing: the faces of a binary little-endian body, each `list uchar int vertex_indices` of 3
// (the face element of every PLY this project writes).
void write_ply_faces(BufferedWriter& out, const model::Mesh& mesh);

}  // namespace sm::format
