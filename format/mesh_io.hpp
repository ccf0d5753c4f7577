#pragma once
// Mesh interchange: PLY (binary little-endian through our own fast reader, ASCII and big-endian
// through OpenMesh) and OBJ (OpenMesh) in; binary little-endian PLY out.
//
// Vertex order is kept exactly: vertex indices are identities in a document, so no reader
// merges, drops or duplicates vertices (OpenMesh's own TriMesh importer would split non-manifold
// fans by duplicating vertices; we import into MeshData directly instead). Polygons become
// triangle fans in order, so a face of n vertices becomes n - 2 consecutive triangles. Vertex
// colours and normals are read when the file has them. A damaged file is a corrupt_data error
// naming the file and the element, row or byte offset — never a crash, an abort, output on the
// terminal, or an allocation the file's size does not justify.

#include <filesystem>
#include <span>

#include "model/error.hpp"
#include "model/mesh.hpp"

namespace sm::format {

// Reads a .ply or .obj mesh (extension compared case-insensitively).
Result<model::MeshData> read_mesh(const std::filesystem::path& path);

Result<model::MeshData> read_ply(const std::filesystem::path& path);
Result<model::MeshData> read_obj(const std::filesystem::path& path);

// Writes binary little-endian PLY: float x y z, float nx ny nz when the mesh has normals, uchar
// red green blue from `colors` when it is not empty (one per vertex; for `export ply --color-by`),
// else the mesh's own colours when it has them; faces as `list uchar int vertex_indices`.
// Atomic: the target is replaced only once the whole file is written and flushed (FMT-20).
Status write_ply(const std::filesystem::path& path, const model::Mesh& mesh,
                 std::span<const model::Rgb8> colors = {});

}  // namespace sm::format
