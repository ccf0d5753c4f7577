#include "dataset/frame_links.hpp"

#include <set>
#include <string>

namespace sm::dataset {

namespace fs = std::filesystem;

Status link_frame_images(const model::Document& doc, const fs::path& source, const fs::path& folder) {
  std::set<fs::path> heads;  // the first components of the frames' relative image paths
  for (const auto& frame : doc.frames())
    for (const std::string* image : {&frame.color_image, &frame.depth_image}) {
      const fs::path path = fs::path(*image).lexically_normal();
      if (image->empty() || path.is_absolute() || path.empty() || *path.begin() == "..") continue;
      heads.insert(*path.begin());
    }
  std::error_code ec;
  const fs::path input = fs::absolute(source, ec).lexically_normal();
  for (const auto& head : heads) {
    const fs::path target = input / head, link = folder / head;
    if (!fs::exists(target, ec) || fs::exists(fs::symlink_status(link, ec))) continue;
    fs::create_symlink(target, link, ec);
    if (ec) return Error(ErrorCode::io, "cannot link the frames' images " + target.string() + ": " + ec.message(), link.string());
  }
  return {};
}

}  // namespace sm::dataset
