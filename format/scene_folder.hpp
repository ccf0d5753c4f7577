#pragma once
// The folder `scenemark generate` writes (spec/generator.md, "Files"): mesh, documents,
// frames, trajectory, intrinsics and the instance table. Written into a temporary folder that
// replaces the target only once complete.

#include <filesystem>
#include <functional>

#include "ops/generate.hpp"

namespace sm::format {

struct SceneFolderReport {
  std::size_t frames_written = 0;
};

// `progress(i, n)` is called after each frame.
Result<SceneFolderReport> write_scene_folder(const std::filesystem::path& dir, const ops::GeneratedScene& scene,
                                             const ops::GenerateRequest& request, bool overwrite,
                                             const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace sm::format
