#include "ops/vertex_colors.hpp"

#include <cmath>

namespace sm::ops {

namespace {
constexpr model::Rgb8 kGrey{160, 160, 160};

model::Rgb8 hsv(double h, double s, double v) {
  const double c = v * s, x = c * (1 - std::fabs(std::fmod(h * 6, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h * 6) % 6) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  auto byte = [&](double t) { return static_cast<std::uint8_t>(std::lround((t + m) * 255)); };
  return {byte(r), byte(g), byte(b)};
}
}  // namespace

std::optional<ColorBy> parse_color_by(std::string_view name) {
  if (name == "rgb") return ColorBy::rgb;
  if (name == "supervertex") return ColorBy::supervertex;
  if (name == "region") return ColorBy::region;
  if (name == "label") return ColorBy::label;
  return std::nullopt;
}

std::string_view to_string(ColorBy by) {
  switch (by) {
    case ColorBy::rgb: return "rgb";
    case ColorBy::supervertex: return "supervertex";
    case ColorBy::region: return "region";
    case ColorBy::label: return "label";
  }
  return "?";
}

model::Rgb8 id_color(std::uint64_t id) {
  // Mix the id so that consecutive ids land far apart on the hue circle.
  id ^= id >> 33;
  id *= 0xff51afd7ed558ccdull;
  id ^= id >> 33;
  const double hue = std::fmod(static_cast<double>(id % 100003) * 0.618033988749895, 1.0);
  const double sat = 0.55 + 0.35 * static_cast<double>((id >> 20) % 3) / 2.0;
  const double val = 0.75 + 0.2 * static_cast<double>((id >> 30) % 2);
  return hsv(hue, sat, val);
}

std::vector<model::Rgb8> vertex_colors(const model::Document& doc, ColorBy by, const SupervertexAdjacency* adjacency) {
  const model::Mesh& mesh = doc.mesh();
  std::vector<model::Rgb8> out(mesh.vertex_count(), kGrey);
  if (by == ColorBy::rgb) {
    if (mesh.has_colors()) out.assign(mesh.colors().begin(), mesh.colors().end());
    return out;
  }
  if (!doc.is_segmented()) return out;
  const auto& seg = *doc.segmentation();
  // Colour per supervertex first (S entries), then spread to vertices.
  const std::vector<model::Rgb8> per_sv = supervertex_colors(doc, by, adjacency);
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = per_sv[seg.supervertex_of(static_cast<model::VertexIndex>(v))];
  return out;
}

std::vector<model::Rgb8> supervertex_colors(const model::Document& doc, ColorBy by, const SupervertexAdjacency* adjacency) {
  if (by == ColorBy::rgb || !doc.is_segmented()) return {};
  std::vector<model::Rgb8> per_sv(doc.supervertex_count(), kGrey);
  std::unordered_map<model::RegionId, model::Rgb8> palette;
  if (by == ColorBy::region) {
    if (adjacency) {
      palette = region_palette(doc, *adjacency);
    } else {
      palette = region_palette(doc, supervertex_adjacency(doc.mesh(), *doc.segmentation()));
    }
  }
  for (model::SupervertexIndex s = 0; s < per_sv.size(); ++s) {
    const model::RegionId r = doc.region_of(s);
    switch (by) {
      case ColorBy::supervertex: per_sv[s] = id_color(s + 1); break;
      case ColorBy::region: per_sv[s] = palette.at(r); break;
      case ColorBy::label: {
        const model::Label* l = doc.label(doc.region(r)->annotation.label);
        if (l) per_sv[s] = l->color;
        break;
      }
      case ColorBy::rgb: break;
    }
  }
  return per_sv;
}

}  // namespace sm::ops
