#pragma once
// PLY meshes with a per-vertex label: ScanNet's `_vh_clean_2.labels.ply` and SceneNN's `<id>.ply`
// (spec/interop.md). The mesh itself is read by mesh_io; this reads and writes the label column.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "model/error.hpp"
#include "model/mesh.hpp"

namespace sm::format {

// The integer vertex property `property` of a binary little-endian or ASCII PLY, one value per
// vertex. A missing property, a non-integer or negative value, or a body cut short is a
// corrupt_data error naming the file, the vertex and the byte offset or line.
Result<std::vector<std::uint32_t>> read_ply_vertex_labels(const std::filesystem::path& path,
                                                          std::string_view property = "label");

enum class PlyLabelType { uint16, uint32 };

struct LabelledPlyOptions {
  PlyLabelType label_type = PlyLabelType::uint16;  // ScanNet: ushort; SceneNN: uint
  bool alpha = true;                               // ScanNet writes uchar alpha (255) after blue
};

// Binary little-endian: float x y z, uchar red green blue [alpha], the label, faces as
// `list uchar int vertex_indices`. `colors` and `labels` have one entry per vertex. Atomic.
Status write_labelled_ply(const std::filesystem::path& path, const model::Mesh& mesh, std::span<const model::Rgb8> colors,
                          std::span<const std::uint32_t> labels, const LabelledPlyOptions& options = {});

}  // namespace sm::format
