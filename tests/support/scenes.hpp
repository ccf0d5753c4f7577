#pragma once
// Small deterministic documents for tests and benchmarks: a triangulated grid with colours,
// block supervertices, and regions grouping blocks.

#include <cstdint>
#include <memory>

#include "model/document.hpp"
#include "ops/history.hpp"

namespace sm::testing {

// A width × height grid of vertices in the z = 0 plane, two triangles per cell.
std::shared_ptr<const model::Mesh> grid_mesh(std::uint32_t width, std::uint32_t height);

// Supervertices are block × block squares of the grid.
std::shared_ptr<const model::Segmentation> block_segmentation(std::uint32_t width, std::uint32_t height,
                                                              std::uint32_t block);

// A grid document segmented into blocks, every `per_region` consecutive supervertices one region,
// a few labels, and `frames` frames of 64×48 pixels. Built through a History so it is a real
// edit sequence; returns the history (the document is its current state).
ops::History segmented_grid(std::uint32_t width, std::uint32_t height, std::uint32_t block,
                            std::uint32_t per_region, std::uint32_t frames = 0, std::uint64_t seed = 1);

// A camera frame looking down at the grid.
model::Frame test_frame(std::uint32_t width = 64, std::uint32_t height = 48);

ops::ChangeMeta meta(const char* title, const char* gesture = "");

}  // namespace sm::testing
