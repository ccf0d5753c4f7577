// scenemark-app end to end under Xvfb: real input events (wxUIActionSimulator → XTest) drive
// the app through a script; the documents it leaves behind are then read with the library.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <algorithm>
#include <set>

#include "format/document_store.hpp"
#include "format/image_io.hpp"
#include "ops/vertex_colors.hpp"
#include "tests/app/app_fixture.hpp"
#include "tests/app/virtual_display.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
using namespace std::chrono_literals;
using testing::AppRun;
using testing::kAppDeadline;
using testing::Scene;

namespace {

// The first label by name: what key 1 assigns (a document of at most nine labels fills the free
// keys alphabetically, APP-31, and a test's settings start empty).
std::string first_label(const model::Document& doc) {
  std::set<std::string> names;
  for (const auto& [id, l] : doc.labels()) names.insert(l.name);
  REQUIRE_FALSE(names.empty());
  return *names.begin();
}

std::size_t labelled_regions(const model::Document& doc, const std::string& name) {
  std::size_t n = 0;
  for (const auto& [id, r] : doc.regions()) {
    const auto* l = doc.label(r.annotation.label);
    n += l && l->name == name;
  }
  return n;
}

// Every region as (vertex count, label name), sorted: a document's regions regardless of ids.
std::vector<std::pair<std::uint64_t, std::string>> region_signature(const model::Document& doc) {
  std::vector<std::pair<std::uint64_t, std::string>> out;
  for (const auto& [id, r] : doc.regions()) {
    const auto* l = doc.label(r.annotation.label);
    out.push_back({r.vertex_count, l ? l->name : ""});
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("APP-1: a Shift+drag merge, a number-key label, undo, redo and save are one change each, saved in the file") {
  Scene scene;
  const auto before = scene.open();
  const std::size_t changes = before.history().changes().size();
  const std::size_t regions = before.history().current().region_count();
  const std::string label = first_label(before.history().current());
  const std::size_t labelled_before = labelled_regions(before.history().current(), label);
  const auto n = [&](std::size_t k) { return std::to_string(changes + k); };
  const auto script = scene.script(
      "expect-changes " + n(0) + "\n"
      "expect-view-ready\n"
      "stroke shift\n"
      "expect-changes " + n(1) + "\n"
      "expect-undo Merge 2 regions\n"
      "expect-title-dirty yes\n"
      "click-stroke-start\n"
      "expect-selected\n"
      "key 1\n"
      "expect-changes " + n(2) + "\n"
      "expect-undo Label " + label + "\n"
      "key ctrl+z\n"
      "expect-changes " + n(3) + "\n"
      "key ctrl+shift+z\n"
      "expect-changes " + n(4) + "\n"
      "key ctrl+z\n"
      "expect-changes " + n(5) + "\n"
      "key ctrl+y\n"
      "expect-changes " + n(6) + "\n"
      "key ctrl+s\n"
      "expect-title-dirty no\n"
      "quit\n");
  const auto log = scene.dir.path() / "app.log";
  {
    AppRun run({scene.doc.string(), "--self-test", script.string()}, log);
    const auto outcome = run.app->wait(kAppDeadline);
    INFO(outcome.err);
    REQUIRE(outcome.finished);
    REQUIRE(outcome.exit_code == 0);
  }
  const auto after = scene.open();
  CHECK(after.journal_report().replayed == 0);  // saved: everything is in the file
  const model::Document& doc = after.history().current();
  CHECK(doc.region_count() == regions - 1);
  CHECK(labelled_regions(doc, label) == labelled_before + 1);
  const auto& log_changes = after.history().changes();
  REQUIRE(log_changes.size() == changes + 6);
  CHECK(log_changes[changes].title == "Merge 2 regions");
  CHECK(log_changes[changes + 1].title == "Label " + label);
  CHECK(log_changes[changes + 2].title == "Undo Label " + label);
  CHECK_FALSE(log_changes[changes + 2].undoes.empty());
  CHECK(log_changes[changes + 3].title == "Label " + label);  // redo re-applies the change
  CHECK(log_changes[changes + 5].title == "Label " + label);
  for (std::size_t i = changes; i < log_changes.size(); ++i) CHECK(log_changes[i].author == "app-tester");
  CHECK(after.history().replay()->content_hash() == doc.content_hash());
}

TEST_CASE("APP-2: edits survive SIGKILL: reopening the document replays them from the journal") {
  Scene scene;
  const auto before = scene.open();
  const std::size_t changes = before.history().changes().size();
  const std::size_t regions = before.history().current().region_count();
  const std::string label = first_label(before.history().current());
  const auto ready = scene.dir.path() / "ready";
  const auto script = scene.script("expect-changes " + std::to_string(changes) + "\nexpect-view-ready\nstroke shift\n" +
                                   "expect-changes " + std::to_string(changes + 1) + "\nclick-stroke-start\nexpect-selected\n" +
                                   "key 1\nexpect-changes " + std::to_string(changes + 2) + "\nready " + ready.string() +
                                   "\nhold\n");
  {
    AppRun run({scene.doc.string(), "--self-test", script.string()}, scene.dir.path() / "app.log");
    const bool edited = testing::wait_for_file(ready, kAppDeadline);
    run.app->kill_now();  // SIGKILL: no chance to save or flush anything
    INFO(run.app->wait(1s).err);
    REQUIRE(edited);
  }
  const auto after = scene.open();
  CHECK(after.journal_report().replayed == 2);
  CHECK(after.history().changes().size() == changes + 2);
  CHECK(after.history().current().region_count() == regions - 1);
  CHECK(after.history().changes().back().title == "Label " + label);
}

TEST_CASE("APP-3: the 3D view shows the scene in its region colours, not a blank canvas") {
  Scene scene;
  const auto shot = scene.dir.path() / "view.png";
  const auto script = scene.script("expect-view-ready\ncolor-by region\nscreenshot " + shot.string() + "\nquit\n");
  {
    AppRun run({scene.doc.string(), "--self-test", script.string()}, scene.dir.path() / "app.log");
    const auto outcome = run.app->wait(kAppDeadline);
    INFO(outcome.err);
    REQUIRE(outcome.exit_code == 0);
  }
  auto image = format::read_image(shot);
  REQUIRE(image.has_value());
  const std::size_t pixels = static_cast<std::size_t>(image->width) * image->height;
  REQUIRE(pixels > 100000);
  // Background is the clear colour (33, 36, 41); the scene must cover a good part of the view.
  std::size_t covered = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    const auto* p = &image->pixels[3 * i];
    covered += std::abs(p[0] - 33) + std::abs(p[1] - 36) + std::abs(p[2] - 41) > 12;
  }
  CHECK(covered > pixels / 5);
  // Shading only scales a colour, so a region's pixels keep its colour's proportions. The
  // largest regions' colours (ops::id_color, as the CLI renders them) must be on screen.
  const auto store = scene.open();
  const model::Document& doc = store.history().current();
  std::vector<std::pair<std::uint64_t, model::RegionId>> by_size;
  for (const auto& [id, r] : doc.regions()) by_size.push_back({r.vertex_count, id});
  std::sort(by_size.rbegin(), by_size.rend());
  int found = 0;
  const int checked = static_cast<int>(std::min<std::size_t>(6, by_size.size()));
  for (int k = 0; k < checked; ++k) {
    const auto c = ops::id_color(raw(by_size[static_cast<std::size_t>(k)].second));
    const double cm = std::max({c[0], c[1], c[2]});
    std::size_t matches = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
      const auto* p = &image->pixels[3 * i];
      const double pm = std::max({p[0], p[1], p[2]});
      if (pm < 40) continue;
      double d = 0;
      for (int ch = 0; ch < 3; ++ch) d += std::abs(p[ch] / pm - c[ch] / cm);
      matches += d < 0.08;
    }
    found += matches >= 50;
  }
  CHECK(found >= checked / 2);
}

TEST_CASE("APP-4: a damaged document and a damaged mesh each give an error dialog, not a crash") {
  testing::TempDir dir;
  const auto bad_doc = dir.path() / "broken.smk";
  const auto bad_mesh = dir.path() / "broken.ply";
  std::ofstream(bad_doc) << "SMK? this is not a scenemark document";
  std::ofstream(bad_mesh) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n";
  const auto script = dir.path() / "script.txt";
  std::ofstream(script) << "expect-error broken.smk\nexpect-no-dialog\nopen " << bad_mesh.string()
                        << "\nexpect-error broken.ply\nexpect-no-dialog\nquit\n";
  testing::VirtualDisplay display;
  testing::Child app(SM_APP_PATH, {bad_doc.string(), "--self-test", script.string()}, testing::gui_environment(display),
                     dir.path() / "app.log");
  const auto outcome = app.wait(kAppDeadline);
  INFO(outcome.err);
  CHECK(outcome.finished);
  CHECK(outcome.signal == 0);
  CHECK(outcome.exit_code == 0);
  CHECK(outcome.err.find("Cannot open") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.path() / "broken.smk.journal"));
}

TEST_CASE("APP-5: bad arguments exit 2 with a usage message, before any window opens") {
  auto r = testing::run_command(SM_APP_PATH, {"--size", "12x", "x.smk"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("usage") != std::string::npos);
  CHECK(testing::run_command(SM_APP_PATH, {"a.smk", "b.smk"}).exit_code == 2);
}

TEST_CASE("APP-6: a double-click in the History panel goes back two changes and another goes forward again, nothing lost") {
  Scene scene;
  const auto before = scene.open();
  const std::size_t changes = before.history().changes().size();
  const std::size_t regions = before.history().current().region_count();
  const std::string label = first_label(before.history().current());
  const std::size_t labelled_before = labelled_regions(before.history().current(), label);
  const std::string last_cli_title = before.history().changes().back().title;
  const auto n = [&](std::size_t k) { return std::to_string(changes + k); };
  // Rows count from 0 (APP-36): row `changes` − 1 is the last change before the app's, row changes + 1 the label.
  const auto script = scene.script(
      "expect-changes " + n(0) + "\n"
      "expect-view-ready\n"
      "stroke shift\n"
      "expect-changes " + n(1) + "\n"
      "click-stroke-start\n"
      "expect-selected\n"
      "key 1\n"
      "expect-changes " + n(2) + "\n"
      "history-activate " + std::to_string(changes - 1) + "\n"
      "expect-changes " + n(4) + "\n"
      "expect-undo " + last_cli_title + "\n"
      "history-activate " + n(1) + "\n"
      "expect-changes " + n(6) + "\n"
      "expect-undo Label " + label + "\n"
      "key ctrl+s\n"
      "expect-title-dirty no\n"
      "quit\n");
  testing::run_self_test(scene, script);
  const auto after = scene.open();
  const auto& log = after.history().changes();
  REQUIRE(log.size() == changes + 6);
  CHECK(log[changes + 2].title == "Undo Label " + label);
  CHECK(log[changes + 3].title == "Undo Merge 2 regions");
  CHECK(log[changes + 4].title == "Merge 2 regions");
  CHECK(log[changes + 5].title == "Label " + label);
  // Back: the document as the CLI left it. Forward: both edits again.
  auto back = after.history().state_at(changes + 4);
  REQUIRE(back);
  CHECK(back->content_hash() == before.history().current().content_hash());
  const model::Document& doc = after.history().current();
  CHECK(doc.region_count() == regions - 1);
  CHECK(labelled_regions(doc, label) == labelled_before + 1);
  CHECK(after.history().replay()->content_hash() == doc.content_hash());
}

TEST_CASE("APP-7: an Alt+drag extracts supervertices into a new region and a Ctrl+drag splits a region, one change each") {
  Scene scene;
  const auto before = scene.open();
  const std::size_t changes = before.history().changes().size();
  const std::size_t regions = before.history().current().region_count();
  const auto n = [&](std::size_t k) { return std::to_string(changes + k); };
  const auto script = scene.script(
      "expect-changes " + n(0) + "\n"
      "expect-view-ready\n"
      "stroke alt\n"
      "expect-changes " + n(1) + "\n"
      "expect-undo Extract\n"
      "stroke ctrl\n"
      "expect-changes " + n(2) + "\n"
      "expect-undo Split region\n"
      "key ctrl+s\n"
      "expect-title-dirty no\n"
      "quit\n");
  testing::run_self_test(scene, script);
  const auto after = scene.open();
  const auto& log = after.history().changes();
  REQUIRE(log.size() == changes + 2);
  CHECK(log[changes].title.rfind("Extract ", 0) == 0);
  CHECK(log[changes + 1].title == "Split region");
  // Extract: one region more, its supervertices taken from a single region of before.
  auto extracted = after.history().state_at(changes + 1);
  REQUIRE(extracted);
  CHECK(extracted->region_count() == regions + 1);
  const model::Document& old = before.history().current();
  for (const auto& [id, r] : extracted->regions()) {
    if (old.region(id)) continue;  // the new region is the one id the old document lacks
    REQUIRE_FALSE(r.supervertices.empty());
    std::set<model::RegionId> sources;
    for (auto sv : r.supervertices) sources.insert(old.region_of_supervertex()[sv]);
    CHECK(sources.size() == 1);
    CHECK(old.region(*sources.begin())->supervertices.size() > r.supervertices.size());
  }
  // Split: more regions again, over the same supervertices.
  const model::Document& doc = after.history().current();
  CHECK(doc.region_count() > regions + 1);
  CHECK(doc.supervertex_count() == old.supervertex_count());
  CHECK(doc.check_invariants().ok());
  CHECK(after.history().replay()->content_hash() == doc.content_hash());
}

TEST_CASE("APP-8: scenemark-app SCANNET_DIR imports the scan as scenemark import scannet does, and a ScanNet TSV loads into the label panel") {
  testing::TempDir dir;
  auto g = testing::run_command(SM_CLI_PATH, {"--quiet", "generate", "--seed", "3", "--vertices", "20000", "--frames", "1",
                                              "-o", (dir.path() / "gen").string()});
  REQUIRE_MESSAGE(g.exit_code == 0, g.err);
  const auto scan = dir.path() / "scan";
  auto e = testing::run_command(SM_CLI_PATH, {"--quiet", "export", "scannet", (dir.path() / "gen" / "ground_truth.smk").string(),
                                              "-o", scan.string()});
  REQUIRE_MESSAGE(e.exit_code == 0, e.err);
  const auto cli_doc = dir.path() / "cli.smk";
  auto i = testing::run_command(SM_CLI_PATH, {"--quiet", "import", "scannet", scan.string(), "-o", cli_doc.string()});
  REQUIRE_MESSAGE(i.exit_code == 0, i.err);
  auto cli = format::DocumentStore::open(cli_doc, format::OpenMode::read);
  REQUIRE(cli.has_value());
  const model::Document& expected = cli->history().current();

  const auto tsv = dir.path() / "labels.tsv";
  std::ofstream(tsv) << "id\traw_category\tcategory\tcount\tnyu40id\n901\tharp\tharp\t3\t40\n902\tgramophone\tgramophone\t2\t39\n";
  const auto script = dir.path() / "script.txt";
  std::ofstream(script) << "expect-changes 1\nexpect-view-ready\nload-labels " << tsv.string() << "\nexpect-labels "
                        << expected.labels().size() + 2 << "\nkey ctrl+s\nexpect-title-dirty no\nquit\n";
  {
    testing::VirtualDisplay display;
    testing::Child app(SM_APP_PATH, {scan.string(), "--self-test", script.string()}, testing::gui_environment(display),
                       dir.path() / "app.log");
    const auto outcome = app.wait(kAppDeadline);
    INFO(outcome.err);
    REQUIRE(outcome.finished);
    REQUIRE(outcome.exit_code == 0);
  }
  const auto made = dir.path() / "scan.smk";  // beside the folder
  REQUIRE(std::filesystem::exists(made));
  auto store = format::DocumentStore::open(made, format::OpenMode::read);
  REQUIRE_MESSAGE(store.has_value(), store.error().what());
  const auto& log = store->history().changes();
  REQUIRE(log.size() == 2);
  CHECK(log[0].title == cli->history().changes()[0].title);  // "Import ScanNet scan"
  CHECK(log[0].author == "app-tester");
  CHECK(log[1].title == "Load labels from labels.tsv");
  // The import itself is the CLI's: the same regions (sizes and labels) and supervertices after
  // the first change (ids differ: each import draws its own).
  auto imported = store->history().state_at(1);
  REQUIRE(imported);
  CHECK(region_signature(*imported) == region_signature(expected));
  CHECK(imported->supervertex_count() == expected.supervertex_count());
  CHECK(imported->mesh().vertex_count() == expected.mesh().vertex_count());
  const model::Document& doc = store->history().current();
  CHECK(doc.region_count() == expected.region_count());
  CHECK(doc.labels().size() == expected.labels().size() + 2);
  bool harp = false;
  for (const auto& [id, l] : doc.labels())
    if (l.name == "harp") harp = l.nyu40_id == 40 && l.scannet_id == 901;
  CHECK(harp);
}
