#pragma once
// A coarse index buffer for drawing while the camera moves (llvmpipe draws ~3M triangles in
// ~190 ms; navigation needs ≤ 100 ms). Vertex clustering on a uniform grid: every face is
// re-indexed to one representative vertex per cell and faces that collapse are dropped. The
// representatives are original vertices, so the same vertex buffers (colours, supervertices)
// serve both levels and a colour update shows in both at once.

#include <cstdint>
#include <vector>

#include "model/huge_allocator.hpp"
#include "model/mesh.hpp"

namespace sm::app {

// Faces (3 indices each) of a coarse version with about `target_faces` faces; empty when the
// mesh is already that small (draw it whole).
model::HugeVector<std::uint32_t> coarse_faces(const model::Mesh& mesh, std::size_t target_faces);

}  // namespace sm::app
