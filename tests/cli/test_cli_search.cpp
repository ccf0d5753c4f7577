// scenemark search | guided-merge | eval search end to end (spec/cli.md CLI-70 … CLI-73): a
// generated, segmented room; proposals listed, accepted as one undoable change, rendered;
// evaluation against the ground truth; bad arguments refused with the file untouched.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>

#include "format/document_store.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/search_rooms.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

testing::CommandResult scenemark(const std::vector<std::string>& args) { return testing::run_command(SM_CLI_PATH, args); }

struct SegmentedRoom {
  testing::TempDir dir;
  fs::path folder = dir.path() / "room";
  fs::path doc = folder / "scene.smk", truth = folder / "ground_truth.smk";
  std::vector<std::string> chair;  // the regions mostly inside the first instance of the most repeated model
  std::string model;

  SegmentedRoom() {
    auto g = scenemark({"--quiet", "generate", "--seed", "3", "--vertices", "120000", "--frames", "0", "--position-noise",
                        "0.002", "-o", folder.string()});
    REQUIRE_MESSAGE(g.exit_code == 0, g.err);
    auto s = scenemark({"--quiet", "segment", doc.string()});
    REQUIRE_MESSAGE(s.exit_code == 0, s.err);
    auto d = format::DocumentStore::open(doc, format::OpenMode::read);
    auto t = format::DocumentStore::open(truth, format::OpenMode::read);
    REQUIRE(d);
    REQUIRE(t);
    const auto& document = d->history().current();
    const auto& gt = t->history().current();
    model = testing::most_repeated_model(gt);
    for (const auto& regions : testing::instance_templates(document, gt, model)) {
      for (const auto r : regions) chair.push_back(model::id_to_hex(model::raw(r)));
      break;
    }
    REQUIRE(!chair.empty());
  }
  std::string template_list() const {
    std::string out;
    for (const auto& r : chair) out += (out.empty() ? "" : ",") + r;
    return out;
  }
};

std::uint64_t content_hash(const fs::path& doc) {
  auto store = format::DocumentStore::open(doc, format::OpenMode::read);
  REQUIRE(store);
  return store->history().current().content_hash();
}

}  // namespace

TEST_CASE("CLI-70 search lists proposals, renders them, and --accept records one undoable change") {
  SegmentedRoom room;
  const auto before = content_hash(room.doc);
  const fs::path png = room.dir.path() / "hits.png";
  auto listed = scenemark({"search", room.doc.string(), "--template", room.template_list(), "--json", "--png", png.string()});
  REQUIRE_MESSAGE(listed.exit_code == 0, listed.err);
  const json report = json::parse(listed.out);
  REQUIRE(report["proposals"].size() >= 2);
  for (const auto& p : report["proposals"]) {
    CHECK(p["cost"].get<double>() < 0.7);
    CHECK(p["error"].get<double>() < 0.4);
  }
  CHECK(fs::file_size(png) > 10000);
  CHECK(content_hash(room.doc) == before);  // listing changes nothing
  CHECK(listed.err.find("searching") != std::string::npos);  // progress on stderr

  auto label = scenemark({"labels", "create", room.doc.string(), "chair"});
  REQUIRE_MESSAGE(label.exit_code == 0, label.err);
  auto accepted = scenemark({"search", room.doc.string(), "--template", room.template_list(), "--accept", "--label", "chair"});
  REQUIRE_MESSAGE(accepted.exit_code == 0, accepted.err);
  CHECK(accepted.out.find("accepted " + std::to_string(report["proposals"].size()) + " proposal") != std::string::npos);
  {
    auto store = format::DocumentStore::open(room.doc, format::OpenMode::read);
    REQUIRE(store);
    const auto& doc = store->history().current();
    const auto* chair = doc.label_by_name("chair");
    REQUIRE(chair);
    std::size_t labelled = 0;
    for (const auto& [id, r] : doc.regions()) labelled += r.annotation.label == chair->id;
    CHECK(labelled == report["proposals"].size());
    CHECK(store->history().changes().back().title == "Accept search proposals");
  }
  auto undone = scenemark({"undo", room.doc.string()});
  REQUIRE_MESSAGE(undone.exit_code == 0, undone.err);
  auto relisted = scenemark({"search", room.doc.string(), "--template", room.template_list(), "--json"});
  REQUIRE(relisted.exit_code == 0);
  CHECK(json::parse(relisted.out)["proposals"] == report["proposals"]);
}

TEST_CASE("CLI-72 eval search prints Table 2's rows") {
  SegmentedRoom room;
  auto r = scenemark({"--quiet", "eval", "search", room.doc.string(), "--truth", room.truth.string(), "--classes", room.model,
                      "--json"});
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  const json e = json::parse(r.out);
  CHECK(e["grouping"] == "note");
  CHECK(e["templates"].size() >= 3);
  CHECK(e["with_alignment"]["f"].get<double>() > 0.5);
  auto text = scenemark({"--quiet", "eval", "search", room.doc.string(), "--truth", room.truth.string(), "--classes", room.model});
  REQUIRE(text.exit_code == 0);
  CHECK(text.out.find("with alignment error") != std::string::npos);
  CHECK(text.out.find("without alignment error") != std::string::npos);
}

TEST_CASE("CLI-73 bad search arguments are refused and the document is left as it was") {
  SegmentedRoom room;
  const auto before = content_hash(room.doc);
  auto unknown = scenemark({"search", room.doc.string(), "--template", "00000000000000ff", "--accept"});
  CHECK(unknown.exit_code != 0);
  CHECK(unknown.err.find("00000000000000ff") != std::string::npos);
  auto garbage = scenemark({"search", room.doc.string(), "--template", "chair"});
  CHECK(garbage.exit_code != 0);
  CHECK(garbage.err.find("--template") != std::string::npos);
  auto threshold = scenemark({"search", room.doc.string(), "--template", room.template_list(), "--shape-threshold", "-1"});
  CHECK(threshold.exit_code != 0);
  auto seed = scenemark({"guided-merge", room.doc.string(), "--template", room.template_list(), "--seed", room.chair[0]});
  CHECK(seed.exit_code != 0);
  CHECK(seed.err.find("part of the template") != std::string::npos);
  auto label = scenemark({"search", room.doc.string(), "--template", room.template_list(), "--accept", "--label", "nosuch"});
  CHECK(label.exit_code != 0);
  CHECK(label.err.find("nosuch") != std::string::npos);
  auto classes = scenemark({"eval", "search", room.doc.string(), "--truth", room.truth.string(), "--classes", "unicorn"});
  CHECK(classes.exit_code != 0);
  CHECK(classes.err.find("unicorn") != std::string::npos);
  CHECK(content_hash(room.doc) == before);
}
