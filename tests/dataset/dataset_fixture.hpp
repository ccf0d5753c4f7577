#pragma once
// What the dataset tests share: small generated scenes in a dataset folder, the scenemark
// command, and reading the files a run leaves (spec/dataset.md).

#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "format/atomic_file.hpp"
#include "format/dataset_files.hpp"
#include "format/scene_folder.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temp_dir.hpp"

namespace sm::testing {

inline CommandResult scenemark(const std::vector<std::string>& args) { return run_command(SM_CLI_PATH, args); }

// `count` generated rooms (seeds 1 …) as DIR/scene_00, DIR/scene_01, …
struct GeneratedDataset {
  TempDir temp;
  std::filesystem::path dir = temp.path() / "dataset";
  std::filesystem::path work = temp.path() / "work";

  explicit GeneratedDataset(std::size_t count, std::size_t vertices = 10'000, std::size_t frames = 2, int width = 64,
                            int height = 48) {
    std::filesystem::create_directories(dir);
    for (std::size_t i = 0; i < count; ++i) {
      ops::GenerateRequest request;
      request.scene.seed = 1 + i;
      request.scene.target_vertices = vertices;
      request.frames.count = frames;
      request.frames.width = width;
      request.frames.height = height;
      auto scene = ops::generate(request);
      REQUIRE_MESSAGE(scene, scene.error().what());
      auto written = format::write_scene_folder(dir / scene_name(i), *scene, request, false);
      REQUIRE_MESSAGE(written, written.error().what());
    }
  }
  static std::string scene_name(std::size_t i) { return "scene_0" + std::to_string(i); }

  CommandResult plan(const std::filesystem::path& into, const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> args{"--quiet", "dataset", "plan", dir.string(), "--layout", "generated", "-o", into.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return scenemark(args);
  }
  CommandResult plan() const { return plan(work); }
  CommandResult run(const std::filesystem::path& at, unsigned jobs = 2) const {
    return scenemark({"--quiet", "dataset", "run", at.string(), "-j", std::to_string(jobs)});
  }
  CommandResult run() const { return run(work); }
};

inline format::TaskResult result_of(const std::filesystem::path& work, const std::string& scene) {
  auto r = format::read_task_result(work / "scenes" / scene / "result.json");
  REQUIRE_MESSAGE(r, r.error().what());
  return *r;
}

// `dataset plan` arguments for projection in chunks of frames (DS-9).
inline std::vector<std::string> projection_stages(std::size_t chunks) {
  return {"--stages", "import,segment,project,export", "--param", "project.chunks=" + std::to_string(chunks)};
}

inline std::string file_text(const std::filesystem::path& path) {
  auto text = format::read_file(path);
  REQUIRE_MESSAGE(text, text.error().what());
  return *text;
}

}  // namespace sm::testing
