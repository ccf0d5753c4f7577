// The scenemark command end to end: verbs, exit codes (spec/cli.md), and bad input that
// must leave every file as it was.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "format/image_io.hpp"
#include "format/mesh_io.hpp"
#include "format/oplog.hpp"
#include "tests/cli/grid_scene.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
using testing::run_command;

namespace {

using testing::scenemark;
using Scene = testing::GridScene;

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

TEST_CASE("CLI-5 CLI-20: undo and redo are folded into the file as they end, save folds a journal left behind, verify stays green") {
  Scene s;
  auto undo = scenemark({"undo", s.doc});
  REQUIRE(undo.exit_code == 0);
  CHECK(undo.out.find("Undo Import room.ply") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(format::journal_path(s.doc)));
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

namespace {
// name → content of every file below `dir`.
std::map<std::string, std::string> folder_contents(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[std::filesystem::relative(e.path(), dir).string()] = *format::read_file(e.path());
  return out;
}
}  // namespace

TEST_CASE("CLI-9: generate writes the scene folder, the same seed gives identical files, another seed others") {
  testing::TempDir dir;
  const auto a = dir.path() / "a", b = dir.path() / "b", c = dir.path() / "c";
  const std::vector<std::string> common{"--vertices", "20000", "--frames", "3", "--width", "128", "--height", "96"};
  auto run = [&](const std::filesystem::path& out, const char* seed) {
    std::vector<std::string> args{"--quiet", "generate", "--seed", seed, "-o", out.string()};
    args.insert(args.end(), common.begin(), common.end());
    return scenemark(args);
  };
  REQUIRE(run(a, "4").exit_code == 0);
  REQUIRE(run(b, "4").exit_code == 0);
  REQUIRE(run(c, "5").exit_code == 0);
  const auto fa = folder_contents(a), fb = folder_contents(b), fc = folder_contents(c);
  for (const char* name : {"scene.ply", "scene.smk", "ground_truth.smk", "instances.tsv", "intrinsics.txt",
                           "trajectory.log", "color/000002.png", "depth/000002.png", "instance/000002.png"}) {
    CAPTURE(name);
    CHECK(fa.contains(name));
  }
  CHECK(fa == fb);
  CHECK(fa.at("scene.ply") != fc.at("scene.ply"));
  CHECK(scenemark({"verify", (a / "ground_truth.smk").string()}).exit_code == 0);

  auto again = run(a, "4");
  CHECK(again.exit_code == 4);
  CHECK(again.err.find("--force") != std::string::npos);
  CHECK(folder_contents(a) == fa);
  auto bad = scenemark({"generate", "--vertices", "12", "-o", (dir.path() / "d").string()});
  CHECK(bad.exit_code == 4);
  CHECK_FALSE(std::filesystem::exists(dir.path() / "d"));
}

TEST_CASE("CLI-10: render writes a PNG of any view and colouring, a frame that does not exist is an error") {
  testing::TempDir dir;
  const auto scene = dir.path() / "s";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "2", "--vertices", "20000", "--frames", "2", "--width", "96",
                     "--height", "72", "-o", scene.string()}).exit_code == 0);
  const std::string gt = (scene / "ground_truth.smk").string();
  for (std::string view : {"top", "iso", "frame:1"})
    for (std::string by : {"rgb", "region", "label"}) {
      CAPTURE(view);
      CAPTURE(by);
      const auto out = dir.path() / (view.substr(0, 3) + by + ".png");
      auto r = scenemark({"--quiet", "render", gt, "--view", view, "--color-by", by, "--width", "200", "--height", "150",
                          "-o", out.string()});
      REQUIRE_MESSAGE(r.exit_code == 0, r.err);
      auto image = format::read_image(out);
      REQUIRE(image);
      CHECK(image->width == 200);
    }
  auto missing = scenemark({"render", gt, "--view", "frame:7", "-o", (dir.path() / "x.png").string()});
  CHECK(missing.exit_code == 4);
  CHECK(missing.err.find("frame 7") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.path() / "x.png"));
  CHECK(scenemark({"render", gt, "--view", "sideways", "-o", (dir.path() / "y.png").string()}).exit_code == 4);
}

TEST_CASE("CLI-11: segment records one undoable change, eval oce compares it with the ground truth") {
  testing::TempDir dir;
  const auto room = dir.path() / "room";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "3", "--vertices", "60000", "--frames", "0", "-o", room.string()})
              .exit_code == 0);
  const std::string doc = (room / "scene.smk").string(), truth = (room / "ground_truth.smk").string();
  const auto before = *format::read_file(doc);
  auto bad = scenemark({"segment", doc, "--k", "-1"});
  CHECK(bad.exit_code == 4);
  CHECK(bad.err.find("k") != std::string::npos);
  CHECK(scenemark({"segment", doc, "--min-size", "0"}).exit_code == 4);
  CHECK(scenemark({"segment", doc, "--gamma", "-0.5"}).exit_code == 4);
  CHECK(scenemark({"segment", doc, "--mode", "magic"}).exit_code == 2);
  CHECK(*format::read_file(doc) == before);
  CHECK_FALSE(std::filesystem::exists(format::journal_path(doc)));

  auto segmented = scenemark({"--quiet", "segment", doc});
  REQUIRE_MESSAGE(segmented.exit_code == 0, segmented.err);
  auto info = scenemark({"info", doc, "--json"});
  CHECK(info.out.find("\"supervertices\":0") == std::string::npos);
  auto oce = scenemark({"eval", "oce", doc, "--truth", truth, "--json"});
  REQUIRE(oce.exit_code == 0);
  CHECK(oce.out.find("\"oce\": ") != std::string::npos);
  // Boundary tolerance 1 (SEG-34) leaves out crease vertices: never a higher error here, and
  // the regions beat the supervertices they group.
  auto oce_value = [&](std::vector<std::string> extra) {
    std::vector<std::string> command{"eval", "oce", doc, "--truth", truth, "--json"};
    command.insert(command.end(), extra.begin(), extra.end());
    const auto r = scenemark(command);
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    return nlohmann::json::parse(r.out).at("oce").get<double>();
  };
  const double tolerant_regions = oce_value({"--boundary-tolerance", "1"});
  CHECK(tolerant_regions <= oce_value({}));
  CHECK(tolerant_regions < oce_value({"--boundary-tolerance", "1", "--level", "supervertex"}));
  CHECK(scenemark({"eval", "oce", doc, "--truth", truth, "--boundary-tolerance", "-1"}).exit_code == 2);
  CHECK(scenemark({"eval", "oce", doc, "--truth", (dir.path() / "none.smk").string()}).exit_code == 3);

  REQUIRE(scenemark({"undo", doc}).exit_code == 0);
  CHECK(scenemark({"info", doc, "--json"}).out.find("\"supervertices\":0") != std::string::npos);
  CHECK(scenemark({"eval", "oce", doc, "--truth", truth}).exit_code == 4);  // not segmented any more
  REQUIRE(scenemark({"redo", doc}).exit_code == 0);
  CHECK(scenemark({"verify", doc}).exit_code == 0);
}

// SEG-35 end to end: a truth region whose label is cleared is void for eval oce and eval effort;
// --count-unlabelled counts it as an object again.
TEST_CASE("SEG-35: eval oce and eval effort leave unlabelled truth regions void unless --count-unlabelled") {
  testing::TempDir dir;
  const auto room = dir.path() / "room";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "3", "--vertices", "20000", "--frames", "0", "-o", room.string()})
              .exit_code == 0);
  const std::string truth = (dir.path() / "truth.smk").string(), doc = (dir.path() / "doc.smk").string();
  std::filesystem::copy_file(room / "ground_truth.smk", truth);
  std::filesystem::copy_file(room / "ground_truth.smk", doc);
  const auto regions = nlohmann::json::parse(scenemark({"regions", truth, "--json"}).out);
  REQUIRE(regions.size() >= 2);
  const std::string kept = regions[0]["id"], voided = regions[1]["id"];
  REQUIRE(scenemark({"--quiet", "label", truth, "--clear", "--region", voided}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "merge", doc, kept, voided}).exit_code == 0);  // wrong only on the void part
  auto json = [&](std::vector<std::string> command) {
    const auto r = scenemark(command);
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    return nlohmann::json::parse(r.out);
  };
  const auto v = json({"eval", "oce", doc, "--truth", truth, "--json"});
  const auto c = json({"eval", "oce", doc, "--truth", truth, "--json", "--count-unlabelled"});
  CHECK(v["oce"].get<double>() == 0.0);
  CHECK(c["oce"].get<double>() > 0.0);
  CHECK(c["objects"].get<int>() == v["objects"].get<int>() + 1);
  const auto ev = json({"eval", "effort", doc, "--truth", truth, "--json"});
  const auto ec = json({"eval", "effort", doc, "--truth", truth, "--json", "--count-unlabelled"});
  CHECK(ev["unlabelled"] == "void");
  CHECK(ev["commands"].get<int>() == 0);  // nothing to separate, every object already labelled
  CHECK(ec["unlabelled"] == "object");
  CHECK(ec["splits"].get<int>() + ec["extracts"].get<int>() == 1);  // the void region separated again
  CHECK(ec["commands_per_object"].get<double>() > 0.0);
}

namespace {
std::string content_hash(const std::string& doc) {
  const auto r = scenemark({"info", doc, "--json"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  return nlohmann::json::parse(r.out).at("content_hash").get<std::string>();
}
// The sessions beside the sources (ctest sets SM_SOURCE_DIR; the source tree otherwise).
std::filesystem::path session_dir() {
  const char* src = std::getenv("SM_SOURCE_DIR");
  return std::filesystem::path(src ? src : ".") / "tests" / "cli" / "sessions";
}
}  // namespace

TEST_CASE("CLI-47: a scripted annotation session, kept as an op log, gives its recorded hash and undoes to the start") {
  testing::TempDir dir;
  const auto room = dir.path() / "room";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "5", "--vertices", "10000", "--frames", "0", "-o", room.string()})
              .exit_code == 0);
  const std::string doc = (room / "scene.smk").string();
  const std::string start = content_hash(doc);
  auto applied = scenemark({"apply", doc, (session_dir() / "annotate_seed5.jsonl").string()});
  REQUIRE_MESSAGE(applied.exit_code == 0, applied.err);
  std::string expected = *format::read_file(session_dir() / "annotate_seed5.hash");
  expected.erase(expected.find_last_not_of("\n") + 1);
  CHECK(content_hash(doc) == expected);
  CHECK(scenemark({"verify", doc}).exit_code == 0);
  const auto session = nlohmann::json::parse(scenemark({"regions", doc, "--json"}).out);
  bool labelled_wall = false;
  for (const auto& r : session) labelled_wall = labelled_wall || (r["label"] == "wall (painted)" && r["note"] == "north wall");
  CHECK(labelled_wall);
  for (int i = 0; i < 11; ++i) REQUIRE(scenemark({"undo", doc}).exit_code == 0);
  CHECK(content_hash(doc) == start);
}

TEST_CASE("CLI-40: refinement verbs refuse bad input with a clear error and leave the document as it was") {
  testing::TempDir dir;
  const auto room = dir.path() / "room";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "2", "--vertices", "20000", "--frames", "0", "-o", room.string()})
              .exit_code == 0);
  const std::string doc = (room / "scene.smk").string(), truth = (room / "ground_truth.smk").string();
  // Unsegmented: nothing to merge.
  CHECK(scenemark({"merge", doc, "--vertices", "1,2"}).err.find("not segmented") != std::string::npos);
  REQUIRE(scenemark({"--quiet", "segment", doc}).exit_code == 0);
  const std::string before = content_hash(doc);
  const auto bytes = *format::read_file(doc);
  const auto regions = nlohmann::json::parse(scenemark({"regions", doc, "--json", "--members"}).out);
  REQUIRE(regions.size() >= 2);
  std::string single;  // a region of one supervertex
  for (const auto& r : regions)
    if (r["members"].size() == 1) single = r["id"];
  REQUIRE_FALSE(single.empty());
  struct Case {
    std::vector<std::string> args;
    int exit;
    std::string fragment;
  };
  const std::vector<Case> cases{
      {{"merge", doc, "0123456789abcdef", regions[0]["id"]}, 4, "unknown region 0123456789abcdef"},
      {{"merge", doc, "nothex", regions[0]["id"]}, 4, "not a region id"},
      {{"merge", doc, regions[0]["id"]}, 4, "at least two"},
      {{"merge", doc}, 4, "no stroke"},
      {{"merge", doc, "--vertices", "1,99999999"}, 4, "vertex 99999999 is out of range"},
      {{"merge", doc, "--points", "1,2"}, 4, "needs 3 numbers"},
      {{"merge", doc, "--screen", "0,0", "--size", "320x240"}, 4, "hits no surface"},
      {{"merge", doc, "--screen", "5000,10"}, 4, "outside"},
      {{"merge", doc, "--vertices", "1", "--points", "1,2,3"}, 2, "excludes"},
      {{"split", doc, "--supervertices", std::to_string(regions[0]["members"][0].get<int>()) + "," +
                                             std::to_string(regions[0]["members"][0].get<int>())}, 4, "one supervertex"},
      {{"label", doc, "sofa", "--region", single}, 4, "unknown label \"sofa\""},
      {{"label", doc, "--region", single}, 4, "give a label"},
      {{"labels", "rename", doc, "nothing", "x"}, 4, "unknown label"},
      {{"labels", "create", doc, "x", "--color", "zz0000"}, 4, "not RRGGBB"},
      {{"extract", doc, "--supervertices", "99999"}, 4, "out of range"},
      {{"eval", "effort", doc, "--truth", (dir.path() / "none.smk").string()}, 3, "none.smk"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.fragment);
    const auto r = scenemark(c.args);
    CHECK(r.exit_code == c.exit);
    CHECK_MESSAGE(r.err.find(c.fragment) != std::string::npos, r.err);
  }
  CHECK(*format::read_file(doc) == bytes);
  CHECK(content_hash(doc) == before);

  // And the happy path: create, label, split, extract, effort.
  CHECK(scenemark({"labels", "create", doc, "chair", "--nyu40", "5"}).exit_code == 0);
  auto labelled = scenemark({"label", doc, "chair", "--region", single, "--note", "chair 1"});
  CHECK(labelled.exit_code == 0);
  CHECK(labelled.out.find("(change 3: ") != std::string::npos);
  CHECK(scenemark({"label", doc, "chair", "--region", single}).out.find("nothing recorded") != std::string::npos);
  const auto list = nlohmann::json::parse(scenemark({"labels", "list", doc, "--json"}).out);
  REQUIRE(list.size() == 1);
  CHECK(list[0]["regions"] == 1);
  CHECK(list[0]["nyu40"] == 5);
  auto effort = scenemark({"eval", "effort", doc, "--truth", truth, "--json"});
  REQUIRE_MESSAGE(effort.exit_code == 0, effort.err);
  const auto e = nlohmann::json::parse(effort.out);
  CHECK(e["oce_after"].get<double>() == doctest::Approx(e["oce_reachable"].get<double>()));
  CHECK(e["commands"].get<int>() > 0);
  CHECK(scenemark({"labels", "delete", doc, "chair"}).exit_code == 4);  // still in use
}

TEST_CASE("CLI-50: diff, merge -o and blame: two annotators' work side by side, combined, and attributed") {
  testing::TempDir dir;
  const auto room = dir.path() / "room";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "4", "--vertices", "20000", "--frames", "0", "-o", room.string()})
              .exit_code == 0);
  const std::string start = (room / "scene.smk").string();
  REQUIRE(scenemark({"--quiet", "segment", start}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "save", start}).exit_code == 0);  // the journal folded: the file alone holds it all
  const std::string a = (dir.path() / "alice.smk").string(), b = (dir.path() / "bob.smk").string();
  std::filesystem::copy_file(start, a);
  std::filesystem::copy_file(start, b);
  const auto regions = nlohmann::json::parse(scenemark({"regions", a, "--json"}).out);
  REQUIRE(regions.size() >= 4);
  const std::string r0 = regions[0]["id"], r1 = regions[1]["id"], r2 = regions[2]["id"], r3 = regions[3]["id"];
  REQUIRE(scenemark({"--author", "alice", "labels", "create", a, "chair"}).exit_code == 0);
  REQUIRE(scenemark({"--author", "alice", "label", a, "chair", "--region", r0}).exit_code == 0);
  REQUIRE(scenemark({"--author", "alice", "merge", a, r2, r3}).exit_code == 0);
  REQUIRE(scenemark({"--author", "bob", "labels", "create", b, "table"}).exit_code == 0);
  REQUIRE(scenemark({"--author", "bob", "label", b, "table", "--region", r1}).exit_code == 0);

  CHECK(nlohmann::json::parse(scenemark({"diff", a, a, "--json"}).out)["empty"] == true);
  const auto d = nlohmann::json::parse(scenemark({"diff", a, b, "--json"}).out);
  CHECK(d["shared_history"] == true);
  CHECK(d["only_a"].size() == 3);
  CHECK(d["only_b"].size() == 2);

  // Disjoint work merges cleanly.
  const std::string merged = (dir.path() / "merged.smk").string();
  auto m = scenemark({"merge", a, b, "-o", merged, "--json"});
  REQUIRE_MESSAGE(m.exit_code == 0, m.err);
  CHECK(nlohmann::json::parse(m.out)["conflicts"].empty());
  CHECK(scenemark({"verify", merged}).exit_code == 0);
  std::map<std::string, std::string> label_of;
  for (const auto& r : nlohmann::json::parse(scenemark({"regions", merged, "--json"}).out))
    label_of[r["id"]] = r["label"].is_null() ? "" : r["label"].get<std::string>();
  CHECK(label_of[r0] == "chair");
  CHECK(label_of[r1] == "table");
  CHECK_FALSE(label_of.contains(r3));  // alice's merge
  // Blame: bob's label through the merge, alice's directly.
  const auto blame = nlohmann::json::parse(scenemark({"blame", merged, "--region", r1, "--json"}).out);
  REQUIRE(blame.size() == 1);
  CHECK(blame[0]["author"] == "bob");
  CHECK(blame[0]["via_merge"] == true);
  CHECK(scenemark({"blame", merged, "--region", "0123456789abcdef"}).exit_code == 4);
  // Undo takes the merge back to alice's state.
  REQUIRE(scenemark({"undo", merged}).exit_code == 0);
  CHECK(content_hash(merged) == content_hash(a));

  // The same region labelled two ways: a conflict, exit 5, nothing written; --prefer resolves.
  REQUIRE(scenemark({"--author", "bob", "labels", "create", b, "stool"}).exit_code == 0);
  REQUIRE(scenemark({"--author", "bob", "label", b, "stool", "--region", r0}).exit_code == 0);
  const std::string conflicted = (dir.path() / "conflicted.smk").string();
  auto c = scenemark({"merge", a, b, "-o", conflicted});
  CHECK(c.exit_code == 5);
  CHECK(c.out.find("(region) region " + r0) != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(conflicted));
  auto resolved = scenemark({"merge", start, a, b, "-o", conflicted, "--prefer", "theirs", "--json"});
  REQUIRE_MESSAGE(resolved.exit_code == 0, resolved.err);
  CHECK(nlohmann::json::parse(resolved.out)["resolved"] == true);
  for (const auto& r : nlohmann::json::parse(scenemark({"regions", conflicted, "--json"}).out))
    if (r["id"] == r0) CHECK(r["label"] == "stool");
  // Bad input: a document over another mesh, a wrong count of documents, a bad --prefer.
  const auto other = dir.path() / "other";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "5", "--vertices", "10000", "--frames", "0", "-o", other.string()})
              .exit_code == 0);
  auto wrong = scenemark({"merge", a, (other / "scene.smk").string(), "-o", (dir.path() / "x.smk").string()});
  CHECK(wrong.exit_code == 4);
  CHECK(wrong.err.find("share no history") != std::string::npos);
  CHECK(scenemark({"diff", a, (other / "scene.smk").string()}).err.find("not over the same mesh") != std::string::npos);
  CHECK(scenemark({"merge", a, "-o", (dir.path() / "y.smk").string()}).exit_code == 4);
  CHECK(scenemark({"merge", a, b, "-o", (dir.path() / "z.smk").string(), "--prefer", "mine"}).exit_code == 2);
}

TEST_CASE("CLI-46: labels load reads a ScanNet label TSV or a plain list as one change, and a bad table changes nothing") {
  testing::TempDir dir;
  const auto room = dir.path() / "room";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "3", "--vertices", "10000", "--frames", "0", "-o", room.string()})
              .exit_code == 0);
  const std::string doc = (room / "scene.smk").string();
  const auto tsv = dir.path() / "labels.tsv";
  {
    std::ofstream out(tsv);
    out << "id\traw_category\tcategory\tcount\tnyu40id\teigen13id\tnyuClass\tnyu40class\n"
        << "2\tchair\tchair\t4000\t5\t4\tchair\tchair\n"
        << "7\ttable\ttable\t1000\t7\t8\ttable\ttable\n";
  }
  auto loaded = scenemark({"labels", "load", doc, tsv.string()});
  REQUIRE_MESSAGE(loaded.exit_code == 0, loaded.err);
  CHECK(loaded.out.find("2 created") != std::string::npos);
  const auto list = dir.path() / "list.txt";
  {
    std::ofstream out(list);
    out << "chair\nlamp\n";
  }
  REQUIRE(scenemark({"labels", "load", doc, list.string()}).exit_code == 0);
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& l : nlohmann::json::parse(scenemark({"labels", "list", doc, "--json"}).out)) by_name[l["name"]] = l;
  CHECK(by_name.size() == 3);
  CHECK(by_name["chair"]["nyu40"] == 5);  // the plain list left the classes alone
  CHECK(by_name["chair"]["scannet"] == 2);
  CHECK(by_name["lamp"]["nyu40"].is_null());
  const std::string before = content_hash(doc);
  {
    std::ofstream out(list);
    out << "chair\nlamp\nchair\n";
  }
  auto bad = scenemark({"labels", "load", doc, list.string()});
  CHECK(bad.exit_code == 4);
  CHECK(bad.err.find("line 3") != std::string::npos);
  CHECK(scenemark({"labels", "load", doc, (dir.path() / "none.tsv").string()}).exit_code == 3);
  CHECK(content_hash(doc) == before);
}
