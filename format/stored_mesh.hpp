#pragma once
// A mesh read from a .smk file keeps the bytes its section was stored in, so that saving it
// again writes them as they are instead of encoding and compressing 4–60 MB again (FMT-22): the
// mesh never changes after import (DESIGN.md), so neither does its section. Only sections of
// this format version are kept, and only while their mesh is alive.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "model/mesh.hpp"
#include "model/segmentation.hpp"

namespace sm::format {

// Keeps a copy of `stored` (one zstd frame of the mesh section) for as long as `mesh` lives.
void remember_stored_mesh(const std::shared_ptr<const model::Mesh>& mesh, std::span<const std::byte> stored);

// The stored section of `mesh` (this very object), if it was read from a file; else null.
std::shared_ptr<const std::vector<std::byte>> stored_mesh_section(const model::Mesh& mesh);

// FMT-23: the same for the segmentations section, the next largest (#V × 4 bytes each): kept
// with the list of segmentations it decoded to, and written as it is while a save's table
// holds exactly those segmentations (the very objects) in that order — every edit but a new
// segmentation, so a CLI verb's fold (CLI-20) re-encodes only the small sections.
void remember_stored_segmentations(const std::vector<std::shared_ptr<const model::Segmentation>>& items,
                                   std::span<const std::byte> stored);
std::shared_ptr<const std::vector<std::byte>> stored_segmentations_section(
    const std::vector<std::shared_ptr<const model::Segmentation>>& items);

}  // namespace sm::format
