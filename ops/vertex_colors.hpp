#pragma once
// Per-vertex colours that show one level of the document: the scan's own colours, the
// supervertices, the regions, or the labels. Shared by PLY export and rendering.

#include <optional>
#include <string_view>
#include <vector>

#include "model/document.hpp"

namespace sm::ops {

enum class ColorBy { rgb, supervertex, region, label };

std::optional<ColorBy> parse_color_by(std::string_view name);
std::string_view to_string(ColorBy by);

// A colour that tells neighbouring ids apart (golden-ratio hues), stable for an id.
model::Rgb8 id_color(std::uint64_t id);

// One colour per vertex. Unsegmented or unlabelled parts are grey.
std::vector<model::Rgb8> vertex_colors(const model::Document& doc, ColorBy by);
// The colour of each supervertex, for the modes in which a vertex takes its supervertex's
// (supervertex, region, label); empty for rgb or an unsegmented document.
std::vector<model::Rgb8> supervertex_colors(const model::Document& doc, ColorBy by);

}  // namespace sm::ops
