// merge of whole documents with each conflict resolved on its own, a merge in progress continued
// after a kill and aborted, a vote of several annotators and their agreement (spec/cli.md
// CLI-100 … CLI-108, spec/merge.md MRG-50 …, spec/format.md FMT-100 …).
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <thread>

#include "format/document_file.hpp"
#include "format/merge_progress.hpp"
#include "format/writer_lock.hpp"
#include "tests/cli/grid_scene.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temp_dir.hpp"

extern char** environ;

using namespace sm;
using testing::scenemark;

namespace {

using Json = nlohmann::json;

// Two annotators from one segmented generated room, who label three regions differently.
struct Annotators {
  testing::TempDir dir;
  std::string base = (dir.path() / "base.smk").string(), alice = (dir.path() / "alice.smk").string(),
              bob = (dir.path() / "bob.smk").string();
  std::vector<std::string> regions;
  std::string path(const std::string& name) const { return (dir.path() / name).string(); }

  Annotators() {
    const auto room = dir.path() / "room";
    REQUIRE(scenemark({"--quiet", "generate", "--seed", "4", "--vertices", "20000", "--frames", "0", "-o", room.string()})
                .exit_code == 0);
    const std::string start = (room / "scene.smk").string();
    REQUIRE(scenemark({"--quiet", "segment", start}).exit_code == 0);
    std::filesystem::copy_file(start, base);
    std::filesystem::copy_file(start, alice);
    std::filesystem::copy_file(start, bob);
    for (const auto& r : Json::parse(scenemark({"regions", base, "--json"}).out)) regions.push_back(r["id"]);
    REQUIRE(regions.size() >= 4);
    const char* alice_labels[] = {"floor", "wall", "chair"};
    const char* bob_labels[] = {"ground", "partition", "table"};
    for (int i = 0; i < 3; ++i) {
      for (auto [who, doc, name] : {std::tuple("alice", alice, alice_labels[i]), std::tuple("bob", bob, bob_labels[i])}) {
        REQUIRE(scenemark({"--quiet", "--author", who, "labels", "create", doc, name}).exit_code == 0);
        REQUIRE(scenemark({"--quiet", "--author", who, "label", doc, name, "--region", regions[i]}).exit_code == 0);
      }
    }
  }

  std::map<std::string, std::string> labels(const std::string& doc) const {
    std::map<std::string, std::string> out;
    for (const auto& r : Json::parse(scenemark({"regions", doc, "--json"}).out))
      out[r["id"]] = r["label"].is_null() ? "" : r["label"].get<std::string>();
    return out;
  }
};

std::string content_hash(const std::string& doc) {
  auto r = scenemark({"info", doc, "--json"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  return Json::parse(r.out).at("content_hash").get<std::string>();
}

// The conflict whose entity names region `id`.
std::string conflict_of(const Json& merge, const std::string& region) {
  for (const auto& c : merge["conflicts"])
    if (c["entity"] == "region " + region) return c["id"].get<std::string>().substr(0, 8);
  FAIL("no conflict on region " << region);
  return {};
}

}  // namespace

TEST_CASE("CLI-101: --resolve per conflict equals the --prefer run on the conflicts chosen alike, --resolutions the same") {
  Annotators a;
  auto listed = scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("m.smk"), "--json"});
  REQUIRE(listed.exit_code == 5);
  const Json conflicts = Json::parse(listed.out);
  REQUIRE(conflicts["conflicts"].size() == 3);
  CHECK(conflicts["unresolved"] == 3);
  const std::string c0 = conflict_of(conflicts, a.regions[0]), c1 = conflict_of(conflicts, a.regions[1]),
                    c2 = conflict_of(conflicts, a.regions[2]);
  // The printed list names each by the same id.
  auto text = scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("m.smk")});
  CHECK(text.out.find("CONFLICT " + c0 + " (region) region " + a.regions[0]) != std::string::npos);

  auto m = scenemark({"--author", "lead", "merge", a.base, a.alice, a.bob, "-o", a.path("m.smk"), "--resolve", c0 + "=ours",
                      "--resolve", c1 + "=theirs", "--resolve", c2 + "=base"});
  REQUIRE_MESSAGE(m.exit_code == 0, m.err);
  REQUIRE(scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("po.smk"), "--prefer", "ours"}).exit_code == 0);
  REQUIRE(scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("pt.smk"), "--prefer", "theirs"}).exit_code == 0);
  const auto merged = a.labels(a.path("m.smk")), ours = a.labels(a.path("po.smk")), theirs = a.labels(a.path("pt.smk")),
             base = a.labels(a.base);
  CHECK(merged.at(a.regions[0]) == ours.at(a.regions[0]));
  CHECK(merged.at(a.regions[0]) == "floor");
  CHECK(merged.at(a.regions[1]) == theirs.at(a.regions[1]));
  CHECK(merged.at(a.regions[1]) == "partition");
  CHECK(merged.at(a.regions[2]) == base.at(a.regions[2]));
  // Every conflict chosen ours one by one is --prefer ours exactly.
  REQUIRE(scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("all.smk"), "--resolve",
                     c0 + "=ours," + c1 + "=ours," + c2 + "=ours"})
              .exit_code == 0);
  CHECK(content_hash(a.path("all.smk")) == content_hash(a.path("po.smk")));
  // HIST-40: the merge change says who chose what; `log` shows it.
  auto history = format::load_document(a.path("m.smk"));
  REQUIRE(history);
  const auto& resolutions = history->changes().back().resolutions;
  REQUIRE(resolutions.size() == 3);
  std::map<std::string, std::string> choice_of;
  for (const auto& r : resolutions) {
    CHECK(r.author == "lead");
    CHECK_FALSE(r.by_prefer);
    choice_of[r.conflict.substr(0, 8)] = r.choice;
  }
  CHECK(choice_of[c0] == "ours");
  CHECK(choice_of[c1] == "theirs");
  CHECK(choice_of[c2] == "base");
  CHECK(scenemark({"log", a.path("m.smk")}).out.find("resolved " + c1 + " (region) region " + a.regions[1] + ": theirs, lead") !=
        std::string::npos);
  // --resolutions: the JSON the merge printed, each conflict given a choice.
  Json file = conflicts;
  for (auto& c : file["conflicts"]) c["choice"] = c["id"].get<std::string>().starts_with(c0) ? "ours" : c["id"].get<std::string>().starts_with(c1) ? "theirs" : "base";
  std::ofstream(a.path("choices.json")) << file.dump();
  auto from_file = scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("f.smk"), "--resolutions", a.path("choices.json")});
  REQUIRE_MESSAGE(from_file.exit_code == 0, from_file.err);
  CHECK(content_hash(a.path("f.smk")) == content_hash(a.path("m.smk")));
  // Some chosen, the rest not: still a conflict, nothing written, the chosen ones shown as chosen.
  auto partial = scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("p.smk"), "--resolve", c0 + "=ours"});
  CHECK(partial.exit_code == 5);
  CHECK(partial.out.find("-> ours") != std::string::npos);
  CHECK(partial.out.find("3 conflicts, 2 unresolved") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(a.path("p.smk")));
  // Bad choices: an id of no conflict, a choice that is none of the three, not an id at all, a bad file.
  auto unknown = scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("x.smk"), "--resolve", "0123abcd=ours"});
  CHECK(unknown.exit_code == 4);
  CHECK(unknown.err.find("no conflict of this merge has this id") != std::string::npos);
  CHECK(scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("x.smk"), "--resolve", c0 + "=mine"}).err.find(
            "expected CONFLICT=ours|theirs|base") != std::string::npos);
  CHECK(scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("x.smk"), "--resolve", "floor=ours"}).exit_code == 4);
  std::ofstream(a.path("bad.json")) << R"({"conflicts": [{"id": "12345678", "choice": "both"}]})";
  auto bad = scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("x.smk"), "--resolutions", a.path("bad.json")});
  CHECK(bad.exit_code == 4);
  CHECK(bad.err.find("conflicts[0].choice") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(a.path("x.smk")));
}

namespace {

// Starts the CLI and kills it with SIGKILL after `delay`; true when the kill came first.
bool killed_after(const std::vector<std::string>& args, std::chrono::microseconds delay) {
  std::vector<std::string> argv_s{SM_CLI_PATH};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&actions);
  std::this_thread::sleep_for(delay);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

}  // namespace

TEST_CASE("CLI-104: a merge in progress keeps every choice, and --continue after kill -9 mid-resolution loses nothing") {
  Annotators a;
  const std::string progress = a.path("merging.smk"), out = a.path("merged.smk");
  auto start = scenemark({"--author", "lead", "merge", a.base, a.alice, a.bob, "-o", out, "--in-progress", progress, "--json"});
  REQUIRE(start.exit_code == 5);
  REQUIRE(std::filesystem::exists(progress));
  CHECK_FALSE(std::filesystem::exists(out));
  const Json listed = Json::parse(start.out);
  const std::string c0 = conflict_of(listed, a.regions[0]), c1 = conflict_of(listed, a.regions[1]),
                    c2 = conflict_of(listed, a.regions[2]);
  // FMT-101: not a document; other verbs say what it is.
  auto info = scenemark({"info", progress});
  CHECK(info.exit_code != 0);
  CHECK(info.err.find("merge in progress") != std::string::npos);
  // The conflicts as data and the merged state so far are in it.
  {
    auto p = format::load_merge_progress(progress);
    REQUIRE(p);
    CHECK(p->conflicts.size() == 3);
    CHECK(p->output == out);
  }
  // One choice, by one person: recorded, two left.
  auto first = scenemark({"--author", "alice", "merge", "--continue", progress, "--resolve", c0 + "=ours"});
  CHECK(first.exit_code == 5);
  CHECK(first.out.find("3 conflicts, 2 unresolved") != std::string::npos);
  // The next choice's run killed at many moments: the file always reads, the first choice is
  // always there, and the second either is or is not — never half.
  bool some_killed = false;
  for (int delay_ms : {0, 2, 5, 10, 20, 40, 80, 160}) {
    some_killed |= killed_after({"--author", "bob", "merge", "--continue", progress, "--resolve", c1 + "=theirs"},
                                std::chrono::milliseconds(delay_ms));
    auto p = format::load_merge_progress(progress);
    REQUIRE_MESSAGE(p.has_value(), (p ? std::string() : p.error().what()));
    REQUIRE(p->choices.contains(c0));
    CHECK(p->choices.at(c0).author == "alice");
    if (p->choices.contains(c1)) CHECK(p->choices.at(c1).choice == ops::Choice::theirs);
  }
  CHECK(some_killed);
  auto last = scenemark({"--author", "bob", "merge", "--continue", progress, "--resolve", c1 + "=theirs", "--resolve",
                         c2 + "=theirs"});
  REQUIRE_MESSAGE(last.exit_code == 0, last.err);
  CHECK_FALSE(std::filesystem::exists(progress));
  const auto labels = a.labels(out);
  CHECK(labels.at(a.regions[0]) == "floor");
  CHECK(labels.at(a.regions[1]) == "partition");
  CHECK(labels.at(a.regions[2]) == "table");
  auto history = format::load_document(out);
  REQUIRE(history);
  std::map<std::string, std::string> author_of;
  for (const auto& r : history->changes().back().resolutions) author_of[r.conflict.substr(0, 8)] = r.author;
  CHECK(author_of[c0] == "alice");
  CHECK(author_of[c1] == "bob");
  CHECK(author_of[c2] == "bob");
  // The same as one merge that chose the same.
  REQUIRE(scenemark({"merge", a.base, a.alice, a.bob, "-o", a.path("direct.smk"), "--resolve", c0 + "=ours", "--resolve",
                     c1 + "=theirs", "--resolve", c2 + "=theirs"})
              .exit_code == 0);
  CHECK(content_hash(out) == content_hash(a.path("direct.smk")));

  // --abort drops a merge in progress, and refuses anything else.
  REQUIRE(scenemark({"merge", a.alice, a.bob, "-o", a.path("never.smk"), "--in-progress", a.path("q.smk")}).exit_code == 5);
  auto abort = scenemark({"merge", "--abort", a.path("q.smk")});
  CHECK(abort.exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(a.path("q.smk")));
  CHECK_FALSE(std::filesystem::exists(a.path("never.smk")));
  // FMT-105: one --continue or --abort at a time; a finished or dropped one leaves no lock file.
  CHECK_FALSE(std::filesystem::exists(a.path("q.smk.lock")));
  REQUIRE(scenemark({"merge", a.alice, a.bob, "-o", a.path("never.smk"), "--in-progress", a.path("l.smk")}).exit_code == 5);
  {
    const std::string before = *format::read_file(a.path("l.smk"));
    auto held = format::WriterLock::take(a.path("l.smk"));
    REQUIRE(held);
    auto busy = scenemark({"merge", "--continue", a.path("l.smk"), "--prefer", "ours"});
    CHECK(busy.exit_code != 0);
    CHECK(busy.err.find("being edited by another process") != std::string::npos);
    CHECK(scenemark({"merge", "--abort", a.path("l.smk")}).exit_code != 0);
    CHECK(*format::read_file(a.path("l.smk")) == before);
    CHECK_FALSE(std::filesystem::exists(a.path("never.smk")));
  }
  CHECK(scenemark({"merge", "--continue", a.path("l.smk"), "--prefer", "ours"}).exit_code == 0);
  CHECK(std::filesystem::exists(a.path("never.smk")));
  CHECK_FALSE(std::filesystem::exists(a.path("l.smk")));
  CHECK_FALSE(std::filesystem::exists(a.path("l.smk.lock")));
  std::filesystem::remove(a.path("never.smk"));
  auto refused = scenemark({"merge", "--abort", a.alice});
  CHECK(refused.exit_code == 4);
  CHECK(std::filesystem::exists(a.alice));
  CHECK(scenemark({"merge", "--continue", a.alice}).err.find("not a merge in progress") != std::string::npos);
  // FMT-103: a damaged merge in progress is an error naming it, not a crash.
  REQUIRE(scenemark({"merge", a.alice, a.bob, "-o", a.path("never.smk"), "--in-progress", a.path("d.smk")}).exit_code == 5);
  {
    std::fstream f(a.path("d.smk"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.write("\xff\xff\xff\xff\xff\xff\xff\xff", 8);
  }
  auto damaged = scenemark({"merge", "--continue", a.path("d.smk")});
  CHECK(damaged.exit_code != 0);
  CHECK(damaged.exit_code != 5);
  CHECK_FALSE(damaged.err.empty());
}

TEST_CASE("CLI-107: merge --strategy vote takes what most annotators gave, ties resolved by annotator, and eval agreement") {
  Annotators a;
  const std::string carol = a.path("carol.smk");
  std::filesystem::copy_file(a.base, carol);
  // Region 0: alice "floor", bob "ground", carol "floor" → floor. Region 1: all three differ → a tie.
  REQUIRE(scenemark({"--quiet", "labels", "create", carol, "floor"}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "label", carol, "floor", "--region", a.regions[0]}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "labels", "create", carol, "door"}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "label", carol, "door", "--region", a.regions[1]}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "labels", "create", carol, "chair"}).exit_code == 0);
  REQUIRE(scenemark({"--quiet", "label", carol, "chair", "--region", a.regions[2]}).exit_code == 0);
  const std::string out = a.path("voted.smk");
  auto tie = scenemark({"merge", a.base, a.alice, a.bob, carol, "-o", out, "--strategy", "vote", "--json"});
  REQUIRE(tie.exit_code == 5);
  const Json ties = Json::parse(tie.out);
  REQUIRE(ties["ties"].size() == 1);
  CHECK(ties["ties"][0]["entity"] == "region " + a.regions[1]);
  const std::string t = ties["ties"][0]["id"].get<std::string>().substr(0, 8);
  auto voted = scenemark({"merge", a.base, a.alice, a.bob, carol, "-o", out, "--strategy", "vote", "--resolve", t + "=2"});
  REQUIRE_MESSAGE(voted.exit_code == 0, voted.err);
  CHECK(voted.out.find("voted: 3 annotators") != std::string::npos);
  const auto labels = a.labels(out);
  CHECK(labels.at(a.regions[0]) == "floor");
  CHECK(labels.at(a.regions[1]) == "partition");  // annotator 2, bob
  CHECK(labels.at(a.regions[2]) == "chair");
  // The agreement per region is in the document's metadata.
  auto history = format::load_document(out);
  REQUIRE(history);
  const auto& metadata = history->current().metadata();
  CHECK(metadata.at("agreement " + a.regions[0]) == "2/3");
  CHECK(metadata.at("agreement " + a.regions[1]) == "1/3");
  CHECK(metadata.at("agreement " + a.regions[3]) == "3/3");  // nobody touched it
  CHECK(history->changes().back().resolutions.at(0).choice == "annotator 2");
  CHECK(scenemark({"merge", a.base, a.alice, a.bob, carol, "-o", a.path("v2.smk"), "--strategy", "vote", "--resolve", t + "=4"})
            .exit_code == 4);

  auto agreement = scenemark({"eval", "agreement", a.alice, a.bob, carol, "--json"});
  REQUIRE_MESSAGE(agreement.exit_code == 0, agreement.err);
  const Json r = Json::parse(agreement.out);
  CHECK(r["pairs"].size() == 3);
  CHECK(r["mean_oce"] == 0.0);  // labels only: the partitions are the same
  CHECK(r["items"].get<int>() > 0);
  REQUIRE(r["fleiss_kappa"].is_number());
  CHECK(r["fleiss_kappa"].get<double>() < 1.0);
  bool floor_seen = false;
  for (const auto& c : r["classes"])
    if (c["label"] == "floor") {
      floor_seen = true;
      CHECK(c["annotators"] == 2);
    }
  CHECK(floor_seen);
  CHECK(scenemark({"eval", "agreement", a.alice}).exit_code != 0);
}
