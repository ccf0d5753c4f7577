#include "format/rgbd_sequence.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <string>

#include "format/image_io.hpp"

namespace sm::format {

namespace {

namespace fs = std::filesystem;

// The number a file's stem ends in ("frame-000042" → 42), if any.
std::optional<std::size_t> stem_number(const fs::path& p) {
  const std::string stem = p.stem().string();
  std::size_t end = stem.size(), begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  if (begin == end || end - begin > 18) return std::nullopt;
  return static_cast<std::size_t>(std::stoull(stem.substr(begin)));
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Result<std::vector<fs::path>> list_images(const fs::path& dir, std::initializer_list<const char*> extensions) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error(ErrorCode::not_found, dir.string() + " is not a folder");
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string ext = lower(it->path().extension().string());
    if (std::any_of(extensions.begin(), extensions.end(), [&](const char* e) { return ext == e; })) files.push_back(it->path());
  }
  if (ec) return Error(ErrorCode::io, "cannot list " + dir.string() + ": " + ec.message());
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    const auto na = stem_number(a), nb = stem_number(b);
    if (na && nb && *na != *nb) return *na < *nb;
    return a.filename() < b.filename();
  });
  return files;
}

}  // namespace

Result<std::vector<RgbdFramePaths>> pair_rgbd_frames(const fs::path& frames_dir, const Trajectory& trajectory,
                                                     TrajectoryFormat format, bool need_depth) {
  auto color = list_images(frames_dir / "color", {".png", ".jpg", ".jpeg"});
  if (!color) return color.error();
  Result<std::vector<fs::path>> depth = std::vector<fs::path>{};
  if (need_depth) depth = list_images(frames_dir / "depth", {".png", ".pgm"});
  if (!depth) return depth.error();
  if (trajectory.frames.empty()) return Error(ErrorCode::invalid_argument, "the trajectory holds no frame");
  std::vector<RgbdFramePaths> out;
  if (format == TrajectoryFormat::scannet) {
    std::map<std::size_t, fs::path> by_number_color, by_number_depth;
    for (const auto& p : *color) if (auto n = stem_number(p)) by_number_color.emplace(*n, p);
    for (const auto& p : *depth) if (auto n = stem_number(p)) by_number_depth.emplace(*n, p);
    for (const auto& f : trajectory.frames) {
      auto c = by_number_color.find(f.index);
      auto d = by_number_depth.find(f.index);
      if (c == by_number_color.end())
        return Error(ErrorCode::not_found, (frames_dir / "color").string() + " has no image of frame " + std::to_string(f.index));
      if (d == by_number_depth.end() && need_depth)
        return Error(ErrorCode::not_found, (frames_dir / "depth").string() + " has no image of frame " + std::to_string(f.index));
      out.push_back({c->second, need_depth ? d->second : fs::path(), f});
    }
    return out;
  }
  const std::size_t n = trajectory.frames.size();
  if (color->size() != n)
    return Error(ErrorCode::invalid_argument, (frames_dir / "color").string() + " holds " + std::to_string(color->size()) +
                                                  " images, the trajectory " + std::to_string(n) + " poses");
  if (need_depth && depth->size() != n)
    return Error(ErrorCode::invalid_argument, (frames_dir / "depth").string() + " holds " + std::to_string(depth->size()) +
                                                  " images, the trajectory " + std::to_string(n) + " poses");
  for (std::size_t i = 0; i < n; ++i) out.push_back({(*color)[i], need_depth ? (*depth)[i] : fs::path(), trajectory.frames[i]});
  return out;
}

Result<ops::RgbdImages> read_rgbd_images(const fs::path& color, const fs::path& depth) {
  ops::RgbdImages images;
  auto c = read_image(color);
  if (!c) return c.error();
  images.color = std::move(*c);
  auto d = read_png16(depth);
  if (!d) return d.error();
  images.depth_width = d->width;
  images.depth_height = d->height;
  images.depth = std::move(d->pixels);
  return images;
}

}  // namespace sm::format
