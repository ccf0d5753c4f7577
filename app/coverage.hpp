#pragma once
// How far labelling has got: the share of vertices in labelled regions, and the largest region
// still unlabelled (what an annotator does next, as in ScanNet's tool).

#include <optional>

#include "model/document.hpp"

namespace sm::app {

struct Coverage {
  std::uint64_t labelled_vertices = 0, vertices = 0;
  std::size_t labelled_regions = 0, regions = 0;
  double percent() const { return vertices == 0 ? 0.0 : 100.0 * static_cast<double>(labelled_vertices) / vertices; }
};

Coverage coverage(const model::Document& doc);
std::optional<model::RegionId> largest_unlabelled_region(const model::Document& doc);

}  // namespace sm::app
