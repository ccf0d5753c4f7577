#pragma once
// Where the scenes of a dataset folder are, for each layout it may have (spec/dataset.md,
// DS-2): one scene per sub-folder that looks like a scene of that layout.

#include <filesystem>
#include <string>
#include <vector>

#include "model/error.hpp"

namespace sm::dataset {

enum class Layout { scannet, scenenn, generated };

Result<Layout> parse_layout(std::string_view name);
std::string_view to_string(Layout layout);

struct FoundScene {
  std::string name;              // the folder's name
  std::filesystem::path folder;  // absolute
};

struct SceneListing {
  std::vector<FoundScene> scenes;        // sorted by name
  std::vector<std::string> ignored;      // sub-folders that are no scene of the layout
};

// ScanNet: sub-folders of DIR/scans (or of DIR) holding a *_vh_clean_2.ply; SceneNN:
// sub-folders <id> holding <id>.ply; generated: sub-folders holding scene.smk.
Result<SceneListing> find_scenes(const std::filesystem::path& dir, Layout layout);

}  // namespace sm::dataset
