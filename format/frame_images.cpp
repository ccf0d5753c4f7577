#include "format/frame_images.hpp"

#include "format/image_io.hpp"
#include "ops/generate.hpp"

namespace sm::format {

Result<std::filesystem::path> frame_image_file(const std::filesystem::path& root, const std::string& image) {
  if (auto problem = model::image_path_problem(image))
    return Error(ErrorCode::invalid_argument, *problem + " (IO-56)", root.string());
  return root / std::filesystem::path(image).lexically_normal();
}

ops::FrameImageSource frame_image_source(const std::filesystem::path& root, const model::Document& doc) {
  return [root, &doc](std::size_t position, bool color, bool depth) -> Result<ops::FrameImages> {
    const model::Frame& f = doc.frames().at(position);
    ops::FrameImages out;
    if (color) {
      auto file = frame_image_file(root, f.color_image);
      if (!file) return file.error().within("colour image " + f.color_image);
      auto rgb = read_image(*file);
      if (!rgb) return rgb.error().within("colour image " + f.color_image);
      out.color = std::move(*rgb);
    }
    if (depth) {
      auto file = frame_image_file(root, f.depth_image);
      if (!file) return file.error().within("depth image " + f.depth_image);
      auto d = read_png16(*file);
      if (!d) return d.error().within("depth image " + f.depth_image);
      out.depth_width = d->width;
      out.depth_height = d->height;
      out.depth_mm = std::move(d->pixels);
    }
    return out;
  };
}

ops::TruthSource truth_mask_source(const std::filesystem::path& dir) {
  return [dir](std::size_t position, int width, int height) -> Result<std::vector<std::int32_t>> {
    const std::string padded = ops::frame_file_name(position), plain = std::to_string(position) + ".png";
    std::filesystem::path path;
    for (const auto& p : {dir / "instance" / padded, dir / "instance" / plain, dir / padded, dir / plain})
      if (std::filesystem::exists(p)) {
        path = p;
        break;
      }
    if (path.empty())
      return Error(ErrorCode::not_found, "no ground-truth mask for frame " + std::to_string(position) + " in " + dir.string() +
                                             " (looked for instance/" + padded + ", instance/" + plain + ", " + padded + ", " + plain + ")");
    auto m = read_decoded(path);
    if (!m) return m.error();
    if (m->channels != 1) return Error(ErrorCode::corrupt_data, path.string() + " is not a single-channel instance image");
    if (m->width != width || m->height != height)
      return Error(ErrorCode::invalid_argument, path.string() + " is " + std::to_string(m->width) + "×" + std::to_string(m->height) +
                                                    ", the frame's camera " + std::to_string(width) + "×" + std::to_string(height));
    // Instance ids: 0 is void, id k is object k − 1; 8 or 16 bits.
    std::vector<std::int32_t> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = (m->bits == 16 ? int{m->words[i]} : int{m->bytes[i]}) - 1;
    return out;
  };
}

}  // namespace sm::format
