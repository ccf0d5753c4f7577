#include "format/frame_images.hpp"

#include "format/image_io.hpp"
#include "ops/generate.hpp"

namespace sm::format {

namespace fs = std::filesystem;

fs::path frame_image_folder(const fs::path& document_folder, const model::Document& doc) {
  const auto it = doc.metadata().find(kImageRootKey);
  if (it == doc.metadata().end() || it->second.empty()) return document_folder;
  return (document_folder / it->second).lexically_normal();  // an absolute root replaces the folder
}

Result<std::optional<std::string>> relinked_image_root(const fs::path& document_folder, const fs::path& images,
                                                       const model::Document& doc) {
  std::error_code ec;
  const fs::path root = fs::absolute(images, ec).lexically_normal();
  if (ec || !fs::is_directory(root, ec))
    return Error(ErrorCode::not_found, images.string() + " is not a folder", "frames relink");
  if (doc.frames().empty()) return Error(ErrorCode::precondition, "the document has no frames to relink", "frames relink");
  for (std::size_t i = 0; i < doc.frames().size(); ++i) {
    const model::Frame& f = doc.frames()[i];
    for (const std::string* image : {&f.color_image, &f.depth_image}) {
      if (image->empty()) continue;
      const fs::path path = root / *image;
      if (!fs::is_regular_file(path, ec))
        return Error(ErrorCode::not_found,
                     "frame " + std::to_string(i) + "'s image " + *image + " is not in " + images.string() + " (no file " +
                         path.string() + ")",
                     "frames relink");
    }
  }
  const fs::path base = fs::absolute(document_folder, ec).lexically_normal();
  fs::path relative = root.lexically_relative(base);
  if (relative.empty()) relative = root;
  const std::string value = relative.generic_string();
  if (value == "." || value.empty()) return std::optional<std::string>{};
  return std::optional<std::string>(value);
}

Result<std::filesystem::path> frame_image_file(const std::filesystem::path& root, const std::string& image) {
  if (auto problem = model::image_path_problem(image))
    return Error(ErrorCode::invalid_argument, *problem + " (IO-56)", root.string());
  return root / std::filesystem::path(image).lexically_normal();
}

// The root a relink recorded (FR2D-51) is a root the user gave: frame paths stay inside it (IO-56).
ops::FrameImageSource frame_image_source(const std::filesystem::path& document_folder, const model::Document& doc) {
  return [root = frame_image_folder(document_folder, doc), &doc](std::size_t position, bool color, bool depth) -> Result<ops::FrameImages> {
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

ops::TruthSource truth_mask_source(const std::filesystem::path& dir, ops::Unlabelled unlabelled) {
  return [dir, unlabelled](std::size_t position, int width, int height) -> Result<std::vector<std::int32_t>> {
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
    auto read_single = [&](const std::filesystem::path& file, const char* what) -> Result<DecodedImage> {
      auto m = read_decoded(file);
      if (!m) return m.error();
      if (m->channels != 1) return Error(ErrorCode::corrupt_data, file.string() + " is not a single-channel " + what + " image");
      if (m->width != width || m->height != height)
        return Error(ErrorCode::invalid_argument, file.string() + " is " + std::to_string(m->width) + "×" + std::to_string(m->height) +
                                                      ", the frame's camera " + std::to_string(width) + "×" + std::to_string(height));
      return m;
    };
    auto m = read_single(path, "instance");
    if (!m) return m.error();
    // Instance ids: 0 is void, id k is object k − 1; 8 or 16 bits.
    auto value = [](const DecodedImage& image, std::size_t i) { return image.bits == 16 ? int{image.words[i]} : int{image.bytes[i]}; };
    std::vector<std::int32_t> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = value(*m, i) - 1;
    // SEG-35 in 2D (FR2D-31): beside instance/, ScanNet's label/ image of the same name gives each
    // pixel's class; an instance pixel of class 0 (unannotated) is void.
    const auto label_path = path.parent_path().filename() == "instance" ? dir / "label" / path.filename() : std::filesystem::path{};
    if (unlabelled == ops::Unlabelled::void_ && !label_path.empty() && std::filesystem::exists(label_path)) {
      auto l = read_single(label_path, "label");
      if (!l) return l.error();
      for (std::size_t i = 0; i < out.size(); ++i)
        if (value(*l, i) == 0) out[i] = -1;
    }
    return out;
  };
}

}  // namespace sm::format
