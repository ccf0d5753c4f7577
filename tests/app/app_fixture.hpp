#pragma once
// What the app's end-to-end tests share: a small generated, segmented, labelled scene made by the
// built CLI, and one run of the app under its own Xvfb.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>

#include "format/document_store.hpp"
#include "tests/app/virtual_display.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temp_dir.hpp"

namespace sm::testing {

using namespace std::chrono_literals;

// Longer than the self-test's own timeout (SelfTest::kTimeoutSeconds): a run that is merely slow
// (a loaded machine) finishes and reports its own failure; a passing run never waits for this.
constexpr auto kAppDeadline = 120s;

// A generated, segmented room with two frames (20k vertices: quick under llvmpipe) and three
// labels (the generator leaves the label set empty).
struct Scene {
  TempDir dir;
  std::filesystem::path doc = dir.path() / "scene.smk";
  Scene() {
    auto g = run_command(SM_CLI_PATH, {"--quiet", "generate", "--seed", "2", "--vertices", "20000", "--frames", "2",
                                                "-o", dir.path().string()});
    REQUIRE_MESSAGE(g.exit_code == 0, g.err);
    auto s = run_command(SM_CLI_PATH, {"--quiet", "segment", doc.string()});
    REQUIRE_MESSAGE(s.exit_code == 0, s.err);
    for (const char* label : {"chair", "table", "wall"}) {
      auto l = run_command(SM_CLI_PATH, {"--quiet", "labels", "create", doc.string(), label});
      REQUIRE_MESSAGE(l.exit_code == 0, l.err);
    }
    // Fold the CLI's journal into the file, so the app's journal holds the app's changes only.
    auto store = format::DocumentStore::open(doc, format::OpenMode::write);
    REQUIRE(store.has_value());
    REQUIRE(store->save().ok());
  }
  format::DocumentStore open() const {
    auto store = format::DocumentStore::open(doc, format::OpenMode::read);
    REQUIRE_MESSAGE(store.has_value(), store.error().what());
    return std::move(*store);
  }
  std::filesystem::path script(const std::string& text) const {
    const auto path = dir.path() / "script.txt";
    std::ofstream(path) << text;
    return path;
  }
};

struct AppRun {
  VirtualDisplay display;
  std::unique_ptr<Child> app;
  AppRun(const std::vector<std::string>& args, const std::filesystem::path& log) {
    app = std::make_unique<Child>(SM_APP_PATH, args, gui_environment(display), log);
  }
};

// Runs the app on `scene`'s document with a self-test script and requires that it finished
// within kAppDeadline and exited 0 (every expect- line of the script held).
inline void run_self_test(const Scene& scene, const std::filesystem::path& script) {
  AppRun run({scene.doc.string(), "--self-test", script.string()}, scene.dir.path() / "app.log");
  const auto outcome = run.app->wait(kAppDeadline);
  INFO(outcome.err);
  REQUIRE(outcome.finished);
  REQUIRE(outcome.exit_code == 0);
}

}  // namespace sm::testing
