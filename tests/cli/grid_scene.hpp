#pragma once
// The scene most CLI tests start from: a 20 × 20 grid mesh written as PLY and imported with the
// built scenemark into a document of its own folder; and the built CLI to run on it.
#include <doctest/doctest.h>

#include <fstream>
#include <string>
#include <vector>

#include "format/atomic_file.hpp"
#include "format/mesh_io.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

namespace sm::testing {

inline CommandResult scenemark(const std::vector<std::string>& args) { return run_command(SM_CLI_PATH, args); }

struct GridScene {
  TempDir dir;
  std::string mesh = (dir.path() / "room.ply").string();
  std::string doc = (dir.path() / "room.smk").string();
  GridScene() {
    REQUIRE(format::write_ply(mesh, *grid_mesh(20, 20)).ok());
    auto r = scenemark({"--quiet", "import", mesh, "-o", doc});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  }
  std::string path(const std::string& name) const { return (dir.path() / name).string(); }
  std::string bytes(const std::string& file) const {
    auto data = format::read_file(file);
    return data ? *data : std::string();
  }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name), std::ios::binary) << text; }
};

}  // namespace sm::testing
