// CLI behaviour that must match the documentation (issue 28): re-segmenting keeps labels
// (SEG-40), 3D points far from the mesh are refused (REF-5), search thresholds are monotone and
// proposals sorted (SRC-26, SRC-27, SRC-46), pose refinement never reports or keeps a worse cost
// (REC-32), Slurm re-runs keep their options (DS-34), exports make their parent folders
// (CLI-14), id prefixes (CLI-44) and the default author (CLI-80).
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

testing::CommandResult scenemark(const std::vector<std::string>& args) { return testing::run_command(SM_CLI_PATH, args); }

// A small generated room: scene.smk (unsegmented) and ground_truth.smk (segmented, labelled).
struct Room {
  testing::TempDir dir;
  fs::path folder = dir.path() / "room";
  fs::path scene = folder / "scene.smk", truth = folder / "ground_truth.smk";
  explicit Room(const std::string& vertices = "20000", const std::string& frames = "0") {
    auto g = scenemark({"--quiet", "generate", "--seed", "3", "--vertices", vertices, "--frames", frames, "--width", "160",
                        "--height", "120", "-o", folder.string()});
    REQUIRE_MESSAGE(g.exit_code == 0, g.err);
  }
};

std::string bytes(const fs::path& path) {
  auto data = format::read_file(path);
  return data ? *data : std::string();
}

std::string text_of(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Vertex → label id of a document's current state (0: unlabelled).
std::vector<std::uint64_t> vertex_labels(const model::Document& doc) {
  std::vector<std::uint64_t> out(doc.mesh().vertex_count(), 0);
  for (const auto& [id, entry] : doc.regions())
    for (const auto v : doc.vertices_of(id)) out[v] = static_cast<std::uint64_t>(entry.annotation.label);
  return out;
}

// An environment variable set for one scope, restored after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value, 1);
    else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace

TEST_CASE("SEG-40: segment carries the labels onto the new regions by vertex majority, and says so") {
  Room room;
  const fs::path doc = room.dir.path() / "labelled.smk";
  fs::copy_file(room.truth, doc);
  auto before = format::DocumentStore::open(doc, format::OpenMode::read);
  REQUIRE(before);
  const model::Document old = before->history().current();

  auto r = scenemark({"--quiet", "segment", doc.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(r.out.find("labels carried over by vertex majority") != std::string::npos);

  auto after = format::DocumentStore::open(doc, format::OpenMode::read);
  REQUIRE(after);
  const model::Document& now = after->history().current();
  const auto old_labels = vertex_labels(old);
  std::size_t labelled = 0;
  for (const auto& [id, entry] : now.regions()) {
    // The label each new region has is the most common old label (unlabelled included) of its vertices.
    std::map<std::uint64_t, std::size_t> votes;
    for (const auto v : now.vertices_of(id)) ++votes[old_labels[v]];
    std::size_t best = 0;
    for (const auto& [label, n] : votes) best = std::max(best, n);
    const auto mine = static_cast<std::uint64_t>(entry.annotation.label);
    CHECK(votes[mine] == best);
    labelled += mine != 0;
  }
  CHECK(labelled > 0);

  // --discard-labels drops them, and says that too.
  auto d = scenemark({"--quiet", "segment", doc.string(), "--discard-labels"});
  REQUIRE_MESSAGE(d.exit_code == 0, d.err);
  CHECK(d.out.find("labels discarded") != std::string::npos);
  auto info = scenemark({"info", doc.string(), "--json"});
  CHECK(json::parse(info.out)["hierarchy"]["labelled_regions"] == 0);
}

TEST_CASE("SEG-40, DS-5: the dataset segment stage keeps the imported labels, import takes a tsv") {
  Room room;
  const fs::path data = room.dir.path() / "scans", work = room.dir.path() / "work";
  auto e = scenemark({"--quiet", "export", "scannet", room.truth.string(), "--scene", "scene0001_00", "-o",
                      (data / "scene0001_00").string()});
  REQUIRE_MESSAGE(e.exit_code == 0, e.err);
  // A label table that lacks the room's labels: the import stage must read it (and fail on it).
  { std::ofstream(data / "labels.txt") << "nothing\n"; }
  auto p = scenemark({"--quiet", "dataset", "plan", data.string(), "--layout", "scannet", "--stages", "import,segment",
                      "--param", "import.tsv=labels.txt", "-o", work.string()});
  REQUIRE_MESSAGE(p.exit_code == 0, p.err);
  auto failed = scenemark({"--quiet", "dataset", "run", work.string()});
  CHECK(failed.exit_code != 0);
  CHECK((failed.out + failed.err).find("is not in the label table") != std::string::npos);  // the table was read

  fs::remove_all(work);
  p = scenemark({"--quiet", "dataset", "plan", data.string(), "--layout", "scannet", "--stages", "import,segment", "-o",
                 work.string()});
  REQUIRE_MESSAGE(p.exit_code == 0, p.err);
  auto run = scenemark({"--quiet", "dataset", "run", work.string()});
  REQUIRE_MESSAGE(run.exit_code == 0, (run.out + run.err));
  const json summary = json::parse(text_of(work / "summary.json"));
  const std::string dumped = summary.dump();
  const std::regex labelled("\"labelled_regions\":([0-9]+)");
  std::smatch m;
  REQUIRE(std::regex_search(dumped, m, labelled));
  CHECK(std::stoi(m[1]) > 0);
  CHECK(dumped.find("labelled_regions_before_segment") != std::string::npos);
}

TEST_CASE("REF-5: a --points point farther than the tolerance from the mesh is refused, naming it and the distance") {
  Room room;
  REQUIRE(scenemark({"--quiet", "segment", room.scene.string()}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "labels", "create", room.scene.string(), "floor"}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "save", room.scene.string()}).exit_code == 0);
  const std::string kept = bytes(room.scene);
  auto far = scenemark({"label", room.scene.string(), "floor", "--points", "2.0,2.0,0.0;2.0,2.0,-1.0"});
  CHECK(far.exit_code == 4);
  CHECK(far.err.find("point 2 (2, 2, -1) is 1.0") != std::string::npos);
  CHECK(far.err.find("m from the mesh") != std::string::npos);
  CHECK(bytes(room.scene) == kept);
  CHECK_FALSE(fs::exists(room.scene.string() + ".journal"));
  // A wider tolerance lets it through (to the nearest vertex, as before).
  auto wide = scenemark({"label", room.scene.string(), "floor", "--points", "2.0,2.0,-1.0", "--tolerance", "1.5"});
  CHECK_MESSAGE(wide.exit_code == 0, wide.err);
  auto near = scenemark({"label", room.scene.string(), "floor", "--points", "2.0,2.0,0.0"});
  CHECK_MESSAGE(near.exit_code == 0, near.err);
}

TEST_CASE("SRC-26, SRC-27: a lower shape threshold only removes proposals above it, proposals come sorted by score (SRC-46)") {
  // The walk-through's room and template: a chair of the round table (docs/walkthrough.md §11).
  testing::TempDir dir;
  const fs::path folder = dir.path() / "room", scene = folder / "scene.smk";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "1", "--vertices", "60000", "--frames", "0", "-o", folder.string()}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "segment", scene.string()}).exit_code == 0);
  const auto proposals = [&](const std::string& threshold) {
    auto r = scenemark({"--quiet", "search", scene.string(), "--points", "2.37,1.11,0.46", "--shape-threshold", threshold, "--json"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    std::vector<std::pair<double, std::string>> out;
    const json found = json::parse(r.out);  // held: a range-for over a temporary's member dangles
    double previous_score = -1;
    for (const auto& p : found["proposals"]) {
      CHECK(p["score"].get<double>() >= previous_score);
      previous_score = p["score"].get<double>();
      out.emplace_back(p["cost"].get<double>(), p["regions"].dump());
    }
    return out;
  };
  const auto all = proposals("0.7");
  REQUIRE(!all.empty());
  for (const double tau : {0.6, 0.5, 0.4, 0.3}) {
    std::vector<std::pair<double, std::string>> expected;
    for (const auto& p : all)
      if (p.first < tau) expected.push_back(p);
    char text[16];
    std::snprintf(text, sizeof text, "%.1f", tau);
    CHECK_MESSAGE(proposals(text) == expected, "τs = " << text);
  }
}

TEST_CASE("REC-32: --refine-poses compares both costs over the same observations and never keeps a worse one") {
  Room room("20000", "4");
  const fs::path out = room.dir.path() / "coloured.smk";
  auto r = scenemark({"reconstruct", room.folder.string(), "--trajectory", (room.folder / "trajectory.log").string(), "--mesh",
                      (room.folder / "scene.ply").string(), "--refine-poses", "-o", out.string()});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  std::smatch m;
  const std::regex kept("photometric cost over the same ([0-9]+) observations ([0-9.]+) -> ([0-9.]+)");
  const std::regex rejected("over the same ([0-9]+) observations from ([0-9.]+) to ([0-9.]+), so every frame keeps");
  if (std::regex_search(r.err, m, kept)) {
    CHECK(std::stod(m[3]) <= std::stod(m[2]));
  } else {
    REQUIRE_MESSAGE(std::regex_search(r.err, m, rejected), r.err);
    CHECK(std::stod(m[3]) > std::stod(m[2]));
  }
  CHECK(std::stoul(m[1]) > 0);
}

TEST_CASE("DS-34: dataset slurm --tasks keeps the partition, memory and time the script was written with") {
  Room room;
  const fs::path data = room.dir.path() / "data", work = room.dir.path() / "work";
  fs::create_directories(data);
  fs::rename(room.folder, data / "room_1");
  REQUIRE(scenemark({"--quiet", "dataset", "plan", data.string(), "--layout", "generated", "-o", work.string()}).exit_code == 0);
  auto first = scenemark({"--quiet", "dataset", "slurm", work.string(), "--partition", "cpu", "--mem", "8192", "--time",
                          "1:00:00", "--max-parallel", "3"});
  REQUIRE_MESSAGE(first.exit_code == 0, first.err);
  auto again = scenemark({"--quiet", "dataset", "slurm", work.string(), "--tasks", "0"});
  REQUIRE_MESSAGE(again.exit_code == 0, again.err);
  const std::string script = text_of(work / "slurm" / "dataset.sbatch");
  CHECK(script.find("#SBATCH --partition=cpu\n") != std::string::npos);
  CHECK(script.find("#SBATCH --mem=8192M\n") != std::string::npos);
  CHECK(script.find("#SBATCH --time=1:00:00\n") != std::string::npos);
  CHECK(script.find("%3\n") != std::string::npos);
  // An option given again replaces only itself.
  REQUIRE(scenemark({"--quiet", "dataset", "slurm", work.string(), "--partition", "gpu"}).exit_code == 0);
  const std::string changed = text_of(work / "slurm" / "dataset.sbatch");
  CHECK(changed.find("#SBATCH --partition=gpu\n") != std::string::npos);
  CHECK(changed.find("#SBATCH --mem=8192M\n") != std::string::npos);
}

TEST_CASE("CLI-14: export makes the output's missing parent folders, and leaves none behind when it fails") {
  Room room;
  const fs::path out = room.dir.path() / "out" / "deep" / "scene0000_00";
  auto e = scenemark({"--quiet", "export", "scannet", room.truth.string(), "-o", out.string()});
  REQUIRE_MESSAGE(e.exit_code == 0, e.err);
  CHECK(fs::is_directory(out));
  auto ply = scenemark({"--quiet", "export", "ply", room.truth.string(), "--color-by", "region", "-o",
                        (room.dir.path() / "plys" / "regions.ply").string()});
  CHECK_MESSAGE(ply.exit_code == 0, ply.err);
  CHECK(fs::exists(room.dir.path() / "plys" / "regions.ply"));
  // A failing export (a document that is not there) makes no folder.
  auto bad = scenemark({"--quiet", "export", "scannet", (room.dir.path() / "absent.smk").string(), "-o",
                        (room.dir.path() / "new" / "scene").string()});
  CHECK(bad.exit_code == 3);
  CHECK_FALSE(fs::exists(room.dir.path() / "new"));
}

TEST_CASE("CLI-44: a unique id prefix names its region, a prefix is never padded into another id") {
  Room room;
  auto listed = scenemark({"regions", room.truth.string(), "--ids"});
  REQUIRE(listed.exit_code == 0);
  const std::string first = listed.out.substr(0, 16);
  REQUIRE(scenemark({"--quiet", "labels", "create", room.truth.string(), "mine"}).exit_code == 0);
  auto r = scenemark({"label", room.truth.string(), "mine", "--region", first.substr(0, 8)});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(r.out.find("labelled " + first + " mine") != std::string::npos);
  auto too_short = scenemark({"label", room.truth.string(), "mine", "--region", first.substr(0, 2)});
  CHECK(too_short.exit_code == 4);
  CHECK(too_short.err.find("too short") != std::string::npos);
  // regions --points: the ids under a stroke, ready for --template / --region / --object.
  auto under = scenemark({"regions", room.truth.string(), "--points", "2.0,2.0,0.0", "--ids"});
  CHECK(under.exit_code == 0);
  CHECK(under.out.size() == 17);  // one id and a newline
}

TEST_CASE("CLI-80: --author defaults to git's user.name, then $USER") {
  if (std::system("git --version >/dev/null 2>&1") != 0) {
    MESSAGE("skipped: git is not installed");
    return;
  }
  Room room;
  { std::ofstream(room.dir.path() / ".gitconfig") << "[user]\n\tname = Ada Lovelace\n"; }
  ScopedEnv home("HOME", room.dir.path().c_str());
  ScopedEnv no_author("SCENEMARK_AUTHOR", nullptr);
  ScopedEnv no_global("GIT_CONFIG_GLOBAL", nullptr);
  REQUIRE(scenemark({"--quiet", "labels", "create", room.truth.string(), "mine"}).exit_code == 0);
  auto log = scenemark({"log", room.truth.string()});
  CHECK(log.out.find("Ada Lovelace") != std::string::npos);
  fs::remove(room.dir.path() / ".gitconfig");
  ScopedEnv user("USER", "ada");
  REQUIRE(scenemark({"--quiet", "labels", "create", room.truth.string(), "other"}).exit_code == 0);
  auto later = scenemark({"log", room.truth.string()});
  CHECK(later.out.find("  ada  ") != std::string::npos);
}

TEST_CASE("CLI-91: git's user.name is read from git's own files as git reads them, and git is asked for what they include") {
  if (std::system("git --version >/dev/null 2>&1") != 0) {
    MESSAGE("skipped: git is not installed");
    return;
  }
  Room room;
  // Outside any repository (the temporary folder), so that only the global file speaks.
  struct ScopedCwd {
    fs::path old = fs::current_path();
    explicit ScopedCwd(const fs::path& to) { fs::current_path(to); }
    ~ScopedCwd() { fs::current_path(old); }
  } cwd(room.dir.path());
  ScopedEnv home("HOME", room.dir.path().c_str());
  ScopedEnv no_xdg("XDG_CONFIG_HOME", nullptr);
  ScopedEnv no_author("SCENEMARK_AUTHOR", nullptr);
  ScopedEnv no_global("GIT_CONFIG_GLOBAL", nullptr);
  {
    std::ofstream(room.dir.path() / ".gitconfig") << "[core]\n\tname = not this\n[User]\n\tName = Grace Hopper ; a comment\n";
  }
  REQUIRE(std::system("test \"$(git config user.name)\" = 'Grace Hopper'") == 0);  // git reads it so too
  REQUIRE(scenemark({"--quiet", "labels", "create", room.truth.string(), "mine"}).exit_code == 0);
  CHECK(scenemark({"log", room.truth.string()}).out.find("Grace Hopper") != std::string::npos);
  // An include is git's to follow.
  { std::ofstream(room.dir.path() / ".gitconfig") << "[include]\n\tpath = more.gitconfig\n"; }
  { std::ofstream(room.dir.path() / "more.gitconfig") << "[user]\n\tname = Included Name\n"; }
  REQUIRE(scenemark({"--quiet", "labels", "create", room.truth.string(), "other"}).exit_code == 0);
  CHECK(scenemark({"log", room.truth.string()}).out.find("Included Name") != std::string::npos);
}
