#include "dataset/layouts.hpp"

#include <algorithm>

namespace sm::dataset {

namespace fs = std::filesystem;

Result<Layout> parse_layout(std::string_view name) {
  if (name == "scannet") return Layout::scannet;
  if (name == "scenenn") return Layout::scenenn;
  if (name == "generated") return Layout::generated;
  return Error(ErrorCode::invalid_argument, "unknown layout '" + std::string(name) + "' (scannet, scenenn or generated)",
               "--layout");
}

std::string_view to_string(Layout layout) {
  switch (layout) {
    case Layout::scannet: return "scannet";
    case Layout::scenenn: return "scenenn";
    case Layout::generated: return "generated";
  }
  return "?";
}

namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_scene(const fs::path& folder, Layout layout) {
  std::error_code ec;
  switch (layout) {
    case Layout::generated: return fs::is_regular_file(folder / "scene.smk", ec);
    case Layout::scenenn: {
      const std::string id = folder.filename().string();
      return fs::is_regular_file(folder / (id + ".ply"), ec);
    }
    case Layout::scannet:
      for (const auto& entry : fs::directory_iterator(folder, ec))
        if (entry.is_regular_file(ec) && ends_with(entry.path().filename().string(), "_vh_clean_2.ply")) return true;
      return false;
  }
  return false;
}

}  // namespace

Result<SceneListing> find_scenes(const fs::path& dir, Layout layout) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error(ErrorCode::io, "not a folder", dir.string());
  fs::path root = fs::absolute(dir, ec).lexically_normal();
  // ScanNet's release keeps the scans in scans/ (and the test scans in scans_test/).
  if (layout == Layout::scannet && fs::is_directory(root / "scans", ec)) root /= "scans";
  SceneListing listing;
  fs::directory_iterator it(root, ec);
  if (ec) return Error(ErrorCode::io, "cannot list: " + ec.message(), root.string());
  for (const auto& entry : it) {
    if (!entry.is_directory(ec)) continue;
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.front() == '.') continue;  // hidden: staging folders, VCS
    if (is_scene(entry.path(), layout))
      listing.scenes.push_back({name, entry.path()});
    else
      listing.ignored.push_back(name);
  }
  std::sort(listing.scenes.begin(), listing.scenes.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::sort(listing.ignored.begin(), listing.ignored.end());
  return listing;
}

}  // namespace sm::dataset
