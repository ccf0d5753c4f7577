#pragma once
// Region colours that tell neighbours apart (spec/refine.md REF-54). A colour hashed from each
// region's id alone gives two adjacent walls the same crimson now and then; here each region
// takes its id's colour unless a neighbour (a region sharing a mesh edge) already has one too
// close to it, and then the first of a few alternative colours of its id that is far enough.
// Regions are coloured in id order, so a region's colour depends only on its id and its
// lower-id neighbours: an edit recolours few regions besides those it touched.

#include <unordered_map>
#include <utility>
#include <vector>

#include "model/document.hpp"

namespace sm::ops {

// The pairs (a < b) of supervertices that share a mesh edge, sorted, each once. Depends only
// on the mesh and the segmentation (both immutable): computed once per segmentation.
struct SupervertexAdjacency {
  std::vector<std::pair<model::SupervertexIndex, model::SupervertexIndex>> pairs;
};
SupervertexAdjacency supervertex_adjacency(const model::Mesh& mesh, const model::Segmentation& segmentation);

// REF-54: one colour per region of `doc`; regions that share an edge differ by at least
// kPaletteApart in RGB wherever one of the candidates allows it.
inline constexpr double kPaletteApart = 90.0;
std::unordered_map<model::RegionId, model::Rgb8> region_palette(const model::Document& doc,
                                                                const SupervertexAdjacency& adjacency);

}  // namespace sm::ops
