// The app as an annotator's everyday tool (issue 25; spec/app.md APP-30 … APP-39), end to end
// under Xvfb: label keys pinned and stable, strokes previewed and cancellable, tools by key.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "tests/app/app_fixture.hpp"

using namespace sm;
using testing::AppRun;
using testing::kAppDeadline;
using testing::Scene;

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The self-test's "preview regions [...] supervertices [...]" lines, in order.
std::vector<std::pair<std::set<std::string>, std::set<std::string>>> previews(const std::string& log) {
  std::vector<std::pair<std::set<std::string>, std::set<std::string>>> out;
  const std::regex line(R"(preview regions \[([^\]]*)\] supervertices \[([^\]]*)\])");
  const auto split = [](const std::string& list) {
    std::set<std::string> items;
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, ',');) items.insert(item);
    return items;
  };
  for (std::sregex_iterator it(log.begin(), log.end(), line), end; it != end; ++it)
    out.push_back({split((*it)[1]), split((*it)[2])});
  return out;
}

std::set<model::SupervertexIndex> members(const model::RegionEntry& r) { return {r.supervertices.begin(), r.supervertices.end()}; }

// Regions whose members differ between two states, or that exist in one only (as hex ids).
std::set<std::string> changed_regions(const model::Document& before, const model::Document& after) {
  std::set<std::string> out;
  for (const auto id : before.region_ids_sorted())
    if (!after.region(id) || members(*after.region(id)) != members(*before.region(id))) out.insert(model::id_to_hex(raw(id)));
  for (const auto id : after.region_ids_sorted())
    if (!before.region(id)) out.insert(model::id_to_hex(raw(id)));
  return out;
}

}  // namespace

TEST_CASE("APP-31 APP-30: a label created in the panel is a key at once, keys stay put after a TSV load, and work "
          "wherever the focus is but in a text field") {
  Scene scene;
  const auto before = scene.open();
  const std::size_t changes = before.history().changes().size();
  const std::size_t labels = before.history().current().labels().size();
  const auto n = [&](std::size_t k) { return std::to_string(changes + k); };
  const auto tsv = scene.dir.path() / "labels.tsv";
  std::ofstream(tsv) << "id\traw_category\tcategory\tcount\tnyu40id\n1\t;amps\t;amps\t1\t40\n2\tac unit\tac unit\t1\t40\n"
                        "3\tarc sofa\tarc sofa\t1\t6\n4\tsofa\tsofa\t9\t6\n5\ttable\ttable\t9\t7\n";
  const auto script = scene.script(
      "expect-changes " + n(0) + "\n"
      "expect-view-ready\n"
      "expect-key 1 chair\n"  // a document of three labels: the free keys, alphabetically
      "expect-key 2 table\n"
      "expect-key 3 wall\n"
      "create-label zebra\n"
      "expect-changes " + n(1) + "\n"
      "expect-key 4 zebra\n"
      "load-labels " + tsv.string() + "\n"
      "expect-labels " + std::to_string(labels + 5) + "\n"
      "expect-key 1 chair\n"
      "expect-key 4 zebra\n"
      "expect-key 5 —\n"
      "search-labels sofa\n"
      "expect-first-label sofa\n"  // exact before "arc sofa"
      "search-labels \n"
      "stroke shift\n"  // merges, and selects the merged region
      "expect-changes " + n(3) + "\n"
      "focus-label-search\n"
      "key 4\n"       // typed into the search box: no label
      "key ctrl+z\n"  // the box's typing, not the document's merge
      "wait 300\n"
      "expect-changes " + n(3) + "\n"
      "search-labels \n"
      "click-button Navigate\n"  // the keyboard on a button now, not the view
      "key 4\n"
      "expect-changes " + n(4) + "\n"
      "expect-undo Label zebra\n"
      "key ctrl+s\n"
      "expect-title-dirty no\n"
      "quit\n");
  testing::run_self_test(scene, script);
  const auto after = scene.open();
  const auto& log = after.history().changes();
  REQUIRE(log.size() == changes + 4);
  CHECK(log[changes].title == "Create label zebra");
  CHECK(log[changes + 1].title == "Load labels from labels.tsv");
  CHECK(log[changes + 2].title == "Merge 2 regions");
  CHECK(log[changes + 3].title == "Label zebra");
}

TEST_CASE("APP-35 REF-51: a stroke's preview while dragging is exactly what its change touches, Esc cancels a stroke, "
          "M / E / S choose the tool") {
  Scene scene;
  const auto before = scene.open();
  const std::size_t changes = before.history().changes().size();
  const auto n = [&](std::size_t k) { return std::to_string(changes + k); };
  const auto script = scene.script(
      "expect-changes " + n(0) + "\n"
      "expect-view-ready\n"
      "stroke shift hold\n"
      "print-preview\n"
      "release\n"
      "expect-changes " + n(1) + "\n"
      "key e\n"
      "expect-tool extract\n"
      "stroke tool hold\n"
      "print-preview\n"
      "release\n"
      "expect-changes " + n(2) + "\n"
      "key s\n"
      "expect-tool split\n"
      "stroke tool hold\n"
      "key escape\n"  // cancels the stroke, keeps the tool
      "release\n"
      "expect-tool split\n"
      "wait 300\n"
      "expect-changes " + n(2) + "\n"
      "key escape\n"  // no stroke: leaves the tool
      "expect-tool navigate\n"
      "quit\n");
  const auto log_path = scene.dir.path() / "app.log";
  {
    AppRun run({scene.doc.string(), "--self-test", script.string()}, log_path);
    const auto outcome = run.app->wait(kAppDeadline);
    INFO(outcome.err);
    REQUIRE(outcome.finished);
    REQUIRE(outcome.exit_code == 0);
  }
  const auto shown = previews(read_text(log_path));
  REQUIRE(shown.size() == 2);
  const auto after = scene.open();
  const auto& log = after.history().changes();
  REQUIRE(log.size() == changes + 2);
  CHECK(log[changes].title == "Merge " + std::to_string(shown[0].first.size()) + " regions");
  auto merged = after.history().state_at(changes + 1);
  REQUIRE(merged);
  CHECK(changed_regions(before.history().current(), *merged) == shown[0].first);
  // Extract: the supervertices that changed region are the previewed ones.
  std::set<std::string> moved;
  const model::Document& doc = after.history().current();
  for (model::SupervertexIndex s = 0; s < doc.supervertex_count(); ++s)
    if (doc.region_of(s) != merged->region_of(s)) moved.insert(std::to_string(s));
  CHECK(moved == shown[1].second);
  CHECK(log[changes + 1].title.rfind("Extract " + std::to_string(moved.size()) + " supervert", 0) == 0);
}

TEST_CASE("APP-39: scenemark-app --help prints the usage and every control, and exits 0") {
  auto r = testing::run_command(SM_APP_PATH, {"--help"});
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("usage: scenemark-app") != std::string::npos);
  for (const char* control : {"F2", "F7", "Home", "Ctrl+0", "Ctrl+G", "PgUp", "Delete", "Ctrl+S", "Esc", "M / E / S"})
    CHECK_MESSAGE(r.out.find(control) != std::string::npos, control);
  CHECK(r.err.empty());
}

TEST_CASE("APP-40: the segmentation's parameters from the app give the change the CLI's segment would record") {
  Scene scene;
  const auto before = scene.open();
  const std::size_t changes = before.history().changes().size();
  const auto script = scene.script("expect-changes " + std::to_string(changes) +
                                   "\nexpect-view-ready\nsegment mode=paper min=40 gamma=0.3\nexpect-changes " +
                                   std::to_string(changes + 1) + "\nkey ctrl+s\nexpect-title-dirty no\nquit\n");
  const auto cli_doc = scene.dir.path() / "cli.smk";
  std::filesystem::copy_file(scene.doc, cli_doc);
  testing::run_self_test(scene, script);
  auto cli = testing::run_command(SM_CLI_PATH, {"--quiet", "segment", cli_doc.string(), "--mode", "paper", "--min-size", "40",
                                                "--gamma", "0.3"});
  REQUIRE_MESSAGE(cli.exit_code == 0, cli.err);
  auto app_store = format::DocumentStore::open(scene.doc, format::OpenMode::read);
  auto cli_store = format::DocumentStore::open(cli_doc, format::OpenMode::read);
  REQUIRE(app_store.has_value());
  REQUIRE(cli_store.has_value());
  const auto& a = app_store->history().changes().back();
  const auto& c = cli_store->history().changes().back();
  CHECK(a.title == c.title);
  CHECK(a.title.find("paper") != std::string::npos);
  CHECK(app_store->history().current().region_count() == cli_store->history().current().region_count());
  CHECK(app_store->history().current().supervertex_count() == cli_store->history().current().supervertex_count());
}

TEST_CASE("APP-41: a self-test step that fails while an error dialog waits ends the app cleanly (exit 1, no abort)") {
  testing::TempDir dir;
  const auto bad_doc = dir.path() / "broken.smk";
  std::ofstream(bad_doc) << "SMK? this is not a scenemark document";
  const auto script = dir.path() / "script.txt";
  std::ofstream(script) << "expect-dialog\nstroke bogus\n";  // fails at once, the dialog still open
  testing::VirtualDisplay display;
  testing::Child app(SM_APP_PATH, {bad_doc.string(), "--self-test", script.string()}, testing::gui_environment(display),
                     dir.path() / "app.log");
  const auto outcome = app.wait(kAppDeadline);
  INFO(outcome.err);
  CHECK(outcome.finished);
  CHECK(outcome.signal == 0);
  CHECK(outcome.exit_code == 1);
  CHECK(outcome.err.find("FAILED") != std::string::npos);
  CHECK(outcome.err.find("invalid pointer") == std::string::npos);
}

TEST_CASE("APP-42: a scan's import warnings are listed in the Warnings tab") {
  testing::TempDir dir;
  auto g = testing::run_command(SM_CLI_PATH, {"--quiet", "generate", "--seed", "3", "--vertices", "20000", "--frames", "0",
                                              "-o", (dir.path() / "gen").string()});
  REQUIRE_MESSAGE(g.exit_code == 0, g.err);
  const auto scan = dir.path() / "scan";
  auto e = testing::run_command(SM_CLI_PATH, {"--quiet", "export", "scannet", (dir.path() / "gen" / "ground_truth.smk").string(),
                                              "-o", scan.string()});
  REQUIRE_MESSAGE(e.exit_code == 0, e.err);
  // Every segGroup's objectId written as a string of digits: one warning each (FMT: read as an integer).
  std::filesystem::path aggregation;
  for (const auto& f : std::filesystem::directory_iterator(scan))
    if (f.path().string().ends_with(".aggregation.json")) aggregation = f.path();
  REQUIRE_FALSE(aggregation.empty());
  const std::string text = read_text(aggregation);
  const std::regex object_id(R"("objectId"\s*:\s*(\d+))");
  const auto count = static_cast<std::size_t>(std::distance(std::sregex_iterator(text.begin(), text.end(), object_id), std::sregex_iterator()));
  REQUIRE(count > 0);
  std::ofstream(aggregation) << std::regex_replace(text, object_id, R"("objectId": "$1")");
  const auto script = dir.path() / "script.txt";
  std::ofstream(script) << "expect-changes 1\nexpect-warnings " << count << "\nquit\n";
  testing::VirtualDisplay display;
  testing::Child app(SM_APP_PATH, {scan.string(), "--self-test", script.string()}, testing::gui_environment(display),
                     dir.path() / "app.log");
  const auto outcome = app.wait(kAppDeadline);
  INFO(outcome.err);
  CHECK(outcome.finished);
  CHECK(outcome.exit_code == 0);
}
