#include "ops/mask_overlay.hpp"

namespace sm::ops {

Result<algo::RgbImage> mask_overlay(const model::Document& doc, const OverlayRequest& request, const algo::RgbImage& color) {
  if (request.frame >= doc.frames().size())
    return Error(ErrorCode::out_of_range, "frame " + std::to_string(request.frame) + " does not exist (the document has " +
                                              std::to_string(doc.frames().size()) + " frames)");
  if (!(request.opacity >= 0 && request.opacity <= 1)) return Error(ErrorCode::invalid_argument, "opacity must be 0 … 1");
  const model::Frame& frame = doc.frames()[request.frame];
  const model::Mask* mask = doc.mask(frame.id);
  if (!mask) return Error(ErrorCode::not_found, "frame " + std::to_string(request.frame) + " has no mask (run project first)");
  const int w = static_cast<int>(mask->width()), h = static_cast<int>(mask->height());
  if (color.width != 0 && (color.width != w || color.height != h))
    return Error(ErrorCode::invalid_argument, "the colour image is " + std::to_string(color.width) + "×" + std::to_string(color.height) +
                                                  ", the mask " + std::to_string(w) + "×" + std::to_string(h));
  algo::RgbImage out = color.width != 0 ? color : algo::RgbImage(w, h);
  const auto pixels = mask->to_pixels();
  const auto tint = [&](model::RegionId r) -> std::optional<model::Rgb8> {
    if (r == model::RegionId::none) return std::nullopt;
    if (request.color_by == ColorBy::label) {
      const auto* region = doc.region(r);
      const auto* label = region ? doc.label(region->annotation.label) : nullptr;
      if (!label) return std::nullopt;
      return label->color;
    }
    return id_color(raw(r));
  };
  const auto a = static_cast<float>(request.opacity);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      std::uint8_t* px = out.at(x, y);
      const bool boundary = (x + 1 < w && pixels[p + 1] != pixels[p]) || (y + 1 < h && pixels[p + static_cast<std::size_t>(w)] != pixels[p]);
      if (boundary) {
        px[0] = px[1] = px[2] = 255;
        continue;
      }
      const auto c = tint(pixels[p]);
      if (!c) continue;
      for (int k = 0; k < 3; ++k)
        px[k] = static_cast<std::uint8_t>((1 - a) * static_cast<float>(px[k]) + a * static_cast<float>((*c)[static_cast<std::size_t>(k)]));
    }
  return out;
}

}  // namespace sm::ops
