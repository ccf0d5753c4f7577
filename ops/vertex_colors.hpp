#pragma once
// Per-vertex colours that show one level of the document: the scan's own colours, the
// supervertices, the regions, or the labels. Shared by PLY export and rendering.

#include <optional>
#include <string_view>
#include <vector>

#include "model/document.hpp"
#include "ops/region_palette.hpp"

namespace sm::ops {

enum class ColorBy { rgb, supervertex, region, label };

std::optional<ColorBy> parse_color_by(std::string_view name);
std::string_view to_string(ColorBy by);

// A colour that tells neighbouring ids apart (golden-ratio hues), stable for an id.
model::Rgb8 id_color(std::uint64_t id);

// One colour per vertex. Unsegmented or unlabelled parts are grey. Regions take
// region_palette's colours (REF-54); `adjacency` is the document's supervertex adjacency when
// the caller keeps it (the app, per segmentation), else it is computed here.
std::vector<model::Rgb8> vertex_colors(const model::Document& doc, ColorBy by,
                                       const SupervertexAdjacency* adjacency = nullptr);
// The colour of each supervertex, for the modes in which a vertex takes its supervertex's
// (supervertex, region, label); empty for rgb or an unsegmented document.
std::vector<model::Rgb8> supervertex_colors(const model::Document& doc, ColorBy by,
                                            const SupervertexAdjacency* adjacency = nullptr);

}  // namespace sm::ops
