// The scenemark command end to end: verbs, exit codes (spec/cli.md), and bad input that
// must leave every file as it was.
#include <doctest/doctest.h>

#include <fstream>

#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "format/mesh_io.hpp"
#include "format/oplog.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
using testing::run_command;

namespace {

testing::CommandResult scenemark(const std::vector<std::string>& args) { return run_command(SM_CLI_PATH, args); }

struct Scene {
  testing::TempDir dir;
  std::string mesh = (dir.path() / "room.ply").string();
  std::string doc = (dir.path() / "room.smk").string();
  Scene() {
    REQUIRE(format::write_ply(mesh, *testing::grid_mesh(20, 20)).ok());
    auto r = scenemark({"--quiet", "import", mesh, "-o", doc});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  }
  std::string bytes(const std::string& path) const {
    auto data = format::read_file(path);
    return data ? *data : std::string();
  }
};

}  // namespace

TEST_CASE("CLI-1: import creates a document that info, log and verify read") {
  Scene s;
  auto info = scenemark({"info", s.doc, "--json"});
  CHECK(info.exit_code == 0);
  CHECK(info.out.find("\"vertices\":400") != std::string::npos);
  auto log = scenemark({"log", s.doc});
  CHECK(log.exit_code == 0);
  CHECK(log.out.find("Import room.ply") != std::string::npos);
  auto verify = scenemark({"verify", s.doc});
  CHECK(verify.exit_code == 0);
  CHECK(verify.out.find("FAILED") == std::string::npos);
}

TEST_CASE("CLI-2: bad arguments exit 2 with a usage message") {
  Scene s;
  CHECK(scenemark({}).exit_code == 2);
  CHECK(scenemark({"frobnicate"}).exit_code == 2);
  CHECK(scenemark({"import", s.mesh}).exit_code == 2);  // no -o
  auto bad = scenemark({"export", "ply", s.doc, "--color-by", "mood", "-o", "x.ply"});
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("mood") != std::string::npos);
  CHECK(scenemark({"info", "--help"}).exit_code == 0);
}

TEST_CASE("CLI-3: a missing file exits 3 naming it, and creates nothing") {
  testing::TempDir dir;
  const std::string missing = (dir.path() / "nothing.ply").string();
  const std::string out = (dir.path() / "out.smk").string();
  auto r = scenemark({"--quiet", "import", missing, "-o", out});
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("nothing.ply") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
  auto info = scenemark({"info", (dir.path() / "absent.smk").string()});
  CHECK(info.exit_code == 3);
  CHECK(info.err.find("absent.smk") != std::string::npos);
}

TEST_CASE("CLI-4: a damaged document exits 4 naming the section, and is left as it was") {
  Scene s;
  std::string data = s.bytes(s.doc);
  data[data.size() / 2] = static_cast<char>(data[data.size() / 2] ^ 0x40);
  {
    std::ofstream(s.doc, std::ios::binary) << data;
  }
  for (std::string verb : {"info", "log", "undo", "verify", "replay"}) {
    CAPTURE(verb);
    auto r = scenemark({verb, s.doc});
    CHECK(r.exit_code == 4);
    CHECK((r.err + r.out).find("section") != std::string::npos);
    CHECK(s.bytes(s.doc) == data);
  }
  CHECK_FALSE(std::filesystem::exists(format::journal_path(s.doc)));
}

TEST_CASE("CLI-5: undo and redo are journaled; save folds the journal; verify stays green") {
  Scene s;
  auto undo = scenemark({"undo", s.doc});
  REQUIRE(undo.exit_code == 0);
  CHECK(undo.out.find("Undo Import room.ply") != std::string::npos);
  CHECK(std::filesystem::exists(format::journal_path(s.doc)));
  auto again = scenemark({"undo", s.doc});
  CHECK(again.exit_code == 4);
  CHECK(again.err.find("nothing to undo") != std::string::npos);
  CHECK(scenemark({"redo", s.doc}).exit_code == 0);
  auto info = scenemark({"info", s.doc, "--json"});
  CHECK(info.out.find("\"changes\":3") != std::string::npos);
  CHECK(scenemark({"verify", s.doc}).exit_code == 0);
  CHECK(scenemark({"--quiet", "save", s.doc}).exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(format::journal_path(s.doc)));
  auto replay = scenemark({"replay", s.doc});
  CHECK(replay.exit_code == 0);
  CHECK(replay.out.find("replayed 3 changes") != std::string::npos);
}

TEST_CASE("CLI-6: apply commits every change of an op log, or none when one is invalid") {
  Scene s;
  const std::string good = (s.dir.path() / "good.jsonl").string();
  const std::string bad = (s.dir.path() / "bad.jsonl").string();
  ops::Change a, b;
  a.title = "Name the scene";
  a.ops.push_back(ops::SetMetadata{"scene", std::nullopt, "living room"});
  b.title = "Rename the scene";
  b.ops.push_back(ops::SetMetadata{"scene", "living room", "lounge"});
  {
    std::ofstream out(good);
    const ops::Change both[] = {a, b};
    format::write_oplog(out, both);
  }
  ops::Change stale = b;
  stale.ops[0] = ops::SetMetadata{"scene", "kitchen", "x"};
  {
    std::ofstream out(bad);
    const ops::Change both[] = {a, stale};
    format::write_oplog(out, both);
  }
  const std::string before = s.bytes(s.doc);
  auto rejected = scenemark({"apply", s.doc, bad});
  CHECK(rejected.exit_code == 4);
  CHECK(rejected.err.find("change 2") != std::string::npos);
  CHECK(rejected.err.find("OP-16.2") != std::string::npos);
  CHECK(s.bytes(s.doc) == before);
  CHECK_FALSE(std::filesystem::exists(format::journal_path(s.doc)));

  auto applied = scenemark({"apply", s.doc, good});
  CHECK_MESSAGE(applied.exit_code == 0, applied.err);
  auto store = format::DocumentStore::open(s.doc, format::OpenMode::read);
  REQUIRE(store);
  CHECK(store->history().current().metadata().at("scene") == "lounge");

  auto garbage = scenemark({"apply", s.doc, s.mesh});
  CHECK(garbage.exit_code == 4);
  CHECK(garbage.err.find("line 1") != std::string::npos);
}

TEST_CASE("CLI-7: a second writer gets a clear error, not a corrupted file") {
  Scene s;
  auto holder = format::DocumentStore::open(s.doc, format::OpenMode::write);
  REQUIRE(holder);
  const std::string before = s.bytes(s.doc);
  auto r = scenemark({"undo", s.doc});
  CHECK(r.exit_code == 5);
  CHECK(r.err.find("being edited by another process") != std::string::npos);
  CHECK(s.bytes(s.doc) == before);
  CHECK(scenemark({"info", s.doc}).exit_code == 0);  // readers are not blocked
}

TEST_CASE("CLI-8: export ply writes the mesh with the chosen colouring") {
  Scene s;
  for (std::string by : {"rgb", "supervertex", "region", "label"}) {
    CAPTURE(by);
    const std::string out = (s.dir.path() / (by + ".ply")).string();
    auto r = scenemark({"--quiet", "export", "ply", s.doc, "--color-by", by, "-o", out});
    REQUIRE(r.exit_code == 0);
    auto mesh = format::read_mesh(out);
    REQUIRE(mesh);
    CHECK(mesh->positions.size() == 400);
    CHECK(mesh->colors.size() == 400);
  }
}
