// The app's search panel and 2D panel end to end under Xvfb (spec/app.md APP-10 … APP-14): the
// script clicks the panels' buttons and drags the brush with real input events; the documents it
// leaves are then read with the library and compared with what the library computes itself.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "format/document_store.hpp"
#include "ops/object_search.hpp"
#include "tests/app/virtual_display.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/search_rooms.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
using namespace std::chrono_literals;

namespace {

constexpr auto kAppDeadline = 120s;  // longer than the self-test's own timeout (see test_app.cpp)

testing::CommandResult scenemark(const std::vector<std::string>& args) { return testing::run_command(SM_CLI_PATH, args); }

std::string hex(model::RegionId r) { return model::id_to_hex(model::raw(r)); }

format::DocumentStore open_store(const std::filesystem::path& doc) {
  auto store = format::DocumentStore::open(doc, format::OpenMode::read);
  // (Not REQUIRE_MESSAGE: with -s doctest evaluates the message on success too, and a Result
  // that holds a value has no error to read.)
  if (!store) FAIL(store.error().what());
  return std::move(*store);
}

void save(const std::filesystem::path& doc) {
  // Fold the CLI's journal into the file, so the app's journal holds the app's changes only.
  auto store = format::DocumentStore::open(doc, format::OpenMode::write);
  REQUIRE(store.has_value());
  REQUIRE(store->save().ok());
}

// A scanned room with repeated chairs (the CLI search test's room: seed 3, 120k vertices),
// segmented; the first instance of its most repeated model is the template, labelled "chair".
struct SearchRoom {
  testing::TempDir dir;
  std::filesystem::path folder = dir.path() / "room";
  std::filesystem::path doc = folder / "scene.smk", truth = folder / "ground_truth.smk";
  std::vector<model::RegionId> chair;
  std::vector<std::vector<model::RegionId>> others;  // the other instances' regions

  SearchRoom() {
    // Generating and segmenting the room takes seconds: done once, copied for each test.
    static const testing::TempDir prepared;
    static const bool made = [&] {
      const auto at = prepared.path() / "room";
      auto g = scenemark({"--quiet", "generate", "--seed", "3", "--vertices", "120000", "--frames", "0", "--position-noise",
                          "0.002", "-o", at.string()});
      REQUIRE_MESSAGE(g.exit_code == 0, g.err);
      auto s = scenemark({"--quiet", "segment", (at / "scene.smk").string()});
      REQUIRE_MESSAGE(s.exit_code == 0, s.err);
      return true;
    }();
    REQUIRE(made);
    std::filesystem::copy(prepared.path() / "room", folder, std::filesystem::copy_options::recursive);
    {
      const auto d = open_store(doc);
      const auto t = open_store(truth);
      const auto instances = testing::instance_templates(d.history().current(), t.history().current(),
                                                         testing::most_repeated_model(t.history().current()));
      REQUIRE(instances.size() >= 2);
      chair = instances.front();
      others.assign(instances.begin() + 1, instances.end());
    }
    REQUIRE(!chair.empty());
    auto l = scenemark({"--quiet", "labels", "create", doc.string(), "chair"});
    REQUIRE_MESSAGE(l.exit_code == 0, l.err);
    std::vector<std::string> label{"--quiet", "label", doc.string(), "chair"};
    for (const auto r : chair) label.insert(label.end(), {"--region", hex(r)});
    auto labelled = scenemark(label);
    REQUIRE_MESSAGE(labelled.exit_code == 0, labelled.err);
    save(doc);
  }
  std::string template_list() const {
    std::string out;
    for (const auto r : chair) out += (out.empty() ? "" : ",") + hex(r);
    return out;
  }
  std::filesystem::path script(const std::string& text) const {
    const auto path = dir.path() / "script.txt";
    std::ofstream(path) << text;
    return path;
  }
};

// The room as the app opens it, with what the library needs to search it for the template.
struct LibrarySearch {
  format::DocumentStore store;
  Result<ops::RegionSamples> samples;
  ops::SearchRequest request;
  explicit LibrarySearch(const SearchRoom& room)
      : store(open_store(room.doc)), samples(Error(ErrorCode::invalid_argument, "not sampled")) {
    request.template_regions = room.chair;
    // Sampled as the app samples: densely enough for the template (SRC-50).
    samples = ops::sample_for_template(start(), {}, [this](const ops::RegionSamples& s) {
      return ops::samples_in(s, request.template_regions);
    });
    REQUIRE(samples.has_value());
  }
  const model::Document& start() const { return store.history().current(); }
  std::size_t changes() const { return store.history().changes().size(); }
};

// Runs the app on `doc` with `script` under its own Xvfb; it must pass every step.
void run_app(const std::filesystem::path& doc, const std::filesystem::path& script) {
  testing::VirtualDisplay display;
  testing::Child app(SM_APP_PATH, {doc.string(), "--self-test", script.string()}, testing::gui_environment(display),
                     script.parent_path() / "app.log");
  const auto outcome = app.wait(kAppDeadline);
  INFO(outcome.err);
  REQUIRE(outcome.finished);
  REQUIRE(outcome.exit_code == 0);
}

// A proposal's vertices: its whole regions' and its supervertex pieces' (SRC-48).
std::set<model::VertexIndex> vertices_of(const model::Document& doc, const ops::Proposal& proposal) {
  std::set<model::VertexIndex> out;
  for (const auto r : proposal.regions)
    for (const auto v : doc.vertices_of(r)) out.insert(v);
  for (const auto sv : proposal.supervertices)
    for (const auto v : doc.segmentation()->vertices_of(sv)) out.insert(v);
  return out;
}

// The region of `doc` whose vertices are exactly `vertices`, if any.
std::optional<model::RegionId> region_with(const model::Document& doc, const std::set<model::VertexIndex>& vertices) {
  REQUIRE(!vertices.empty());
  const model::RegionId r = doc.region_of_vertex(*vertices.begin());
  const auto& mine = doc.vertices_of(r);
  if (std::set<model::VertexIndex>(mine.begin(), mine.end()) != vertices) return std::nullopt;
  return r;
}

}  // namespace

TEST_CASE("APP-10: the search panel runs the search in the background and an accepted proposal is merged and labelled like the template, one change") {
  SearchRoom room;
  const LibrarySearch lib(room);
  const model::Document& start = lib.start();
  const std::size_t changes = lib.changes();
  // What the library proposes for the same template: the app must accept exactly the first.
  auto found = ops::search_objects(start, *lib.samples, lib.request);
  REQUIRE(found.has_value());
  REQUIRE_MESSAGE(!found->proposals.empty(), "the library finds no copy of the template: nothing for the app to accept");
  const ops::Proposal& first = found->proposals.front();
  const auto script = room.script("expect-changes " + std::to_string(changes) + "\n"
                                  "expect-view-ready\n"
                                  "tab search\n"
                                  "search-template " + room.template_list() + "\n"
                                  "click-button Search\n"
                                  "expect-searches 1\n"
                                  "expect-proposals " + std::to_string(found->proposals.size()) + "\n"
                                  "click-button Accept\n"
                                  "expect-changes " + std::to_string(changes + 1) + "\n"
                                  "expect-accepted 1\n"
                                  "expect-undo Accept search proposal\n"
                                  "quit\n");
  run_app(room.doc, script);

  const auto after = open_store(room.doc);  // the journal replays the app's change
  CHECK(after.journal_report().replayed == 1);
  const model::Document& doc = after.history().current();
  REQUIRE(after.history().changes().size() == changes + 1);
  const ops::Change& change = after.history().changes().back();
  CHECK(change.title == "Accept search proposal");
  CHECK(change.author == "app-tester");
  // The proposal's regions are one region now, labelled chair; everything else as it was.
  const auto merged = region_with(doc, vertices_of(start, first));
  REQUIRE_MESSAGE(merged.has_value(), "the first proposal's vertices are not one region");
  if (!first.regions.empty()) CHECK(*merged == first.regions.front());  // the first keeps its id (REF-10)
  const auto* label = doc.label(doc.region(*merged)->annotation.label);
  REQUIRE(label != nullptr);
  CHECK(label->name == "chair");
  CHECK(doc.region_count() == start.region_count() - (first.regions.size() - 1));
  // The change is what ops::accept_proposals records for that proposal, op for op.
  ops::History library(start);
  auto same = library.edit(ops::ChangeMeta{.author = "app-tester", .time_ms = 0, .title = "Accept search proposal", .gesture = {}}, [&](ops::ChangeBuilder& b) -> Status {
    auto objects = ops::accept_proposals(b, {&first, 1}, ops::template_label(start, room.chair));
    return objects ? Status{} : Status{objects.error()};
  });
  REQUIRE(same.has_value());
  CHECK(library.current().content_hash() == doc.content_hash());
}

TEST_CASE("APP-11: guided merge grows the selected region in the background, and accepting its result is one change") {
  SearchRoom room;
  const LibrarySearch lib(room);
  const model::Document& start = lib.start();
  const std::size_t changes = lib.changes();
  // A seed in another copy of the chair that the library grows beyond itself.
  std::optional<model::RegionId> seed;
  ops::Proposal grown;
  for (const auto& instance : room.others) {
    for (const auto r : instance) {
      auto g = ops::guided_merge(start, *lib.samples, lib.request, r);
      if (!g) {
        MESSAGE("region " << hex(r) << " cannot seed a guided merge: " << g.error().what());
        continue;
      }
      if (g->proposal.regions.size() >= 2) {
        seed = r;
        grown = g->proposal;
        break;
      }
    }
    if (seed) break;
  }
  REQUIRE_MESSAGE(seed.has_value(), "no region of another chair grows under guided merge");
  const auto script = room.script("expect-changes " + std::to_string(changes) + "\n"
                                  "expect-view-ready\n"
                                  "tab search\n"
                                  "search-template " + room.template_list() + "\n"
                                  "select-region " + hex(*seed) + "\n"
                                  "click-button Guided merge\n"
                                  "expect-searches 1\n"
                                  "expect-proposals 1\n"
                                  "click-button Accept\n"
                                  "expect-changes " + std::to_string(changes + 1) + "\n"
                                  "expect-undo Guided merge\n"
                                  "quit\n");
  run_app(room.doc, script);

  const auto after = open_store(room.doc);
  const model::Document& doc = after.history().current();
  REQUIRE(after.history().changes().size() == changes + 1);
  CHECK(after.history().changes().back().title == "Guided merge");
  const auto merged = region_with(doc, vertices_of(start, grown));
  REQUIRE_MESSAGE(merged.has_value(), "the grown regions are not one region");
  const auto* label = doc.label(doc.region(*merged)->annotation.label);
  REQUIRE(label != nullptr);
  CHECK(label->name == "chair");
}

TEST_CASE("APP-13: the 2D panel projects the frames in the background, a brush stroke paints the mask, undo restores it, and Aligned projects again with alignment") {
  testing::TempDir dir;
  const auto doc = dir.path() / "scene.smk", copy = dir.path() / "cli.smk", aligned_copy = dir.path() / "cli_aligned.smk";
  auto g = scenemark({"--quiet", "generate", "--seed", "2", "--vertices", "20000", "--frames", "2", "--width", "320",
                      "--height", "240", "-o", dir.path().string()});
  REQUIRE_MESSAGE(g.exit_code == 0, g.err);
  auto s = scenemark({"--quiet", "segment", doc.string()});
  REQUIRE_MESSAGE(s.exit_code == 0, s.err);
  save(doc);
  std::filesystem::copy_file(doc, copy);
  std::filesystem::copy_file(doc, aligned_copy);
  // The CLI's projections of the same document: the app must record the same masks.
  auto p = scenemark({"--quiet", "project", copy.string()});
  REQUIRE_MESSAGE(p.exit_code == 0, p.err);
  auto pa = scenemark({"--quiet", "project", aligned_copy.string(), "--align"});
  REQUIRE_MESSAGE(pa.exit_code == 0, pa.err);

  const auto before = open_store(doc);
  const model::Document& start = before.history().current();
  const std::size_t changes = before.history().changes().size();
  // The brush paints the smallest region (never what the middle of a frame shows already).
  model::RegionId brush = model::RegionId::none;
  std::uint64_t fewest = ~0ull;
  for (const auto& [id, r] : start.regions())
    if (r.vertex_count < fewest) fewest = r.vertex_count, brush = id;
  const std::string n = std::to_string(changes);
  const auto path = dir.path() / "script.txt";
  std::ofstream(path) << "expect-changes " + n + "\n"
                         "expect-view-ready\n"
                         "tab frame\n"
                         "click-button Project\n"
                         "expect-masks 2\n"
                         "expect-changes " + std::to_string(changes + 1) + "\n"
                         "expect-undo Project regions into frames\n"
                         "select-region " + hex(brush) + "\n"
                         "click-button Brush\n"
                         "brush-stroke\n"
                         "expect-changes " + std::to_string(changes + 2) + "\n"
                         "expect-undo Paint mask of frame 0\n"
                         "key ctrl+z\n"
                         "expect-changes " + std::to_string(changes + 3) + "\n"
                         "click-button Brush\n"
                         "projection aligned\n"
                         "click-button Project\n"
                         "expect-changes " + std::to_string(changes + 4) + "\n"
                         "expect-undo Project and align regions into frames\n"
                         "quit\n";
  run_app(doc, path);

  const auto after = open_store(doc);
  const ops::History& history = after.history();
  REQUIRE(history.changes().size() == changes + 4);
  CHECK(history.changes()[changes].title == "Project regions into frames");
  CHECK(history.changes()[changes + 1].title == "Paint mask of frame 0");
  CHECK(history.changes()[changes + 2].title == "Undo Paint mask of frame 0");
  const auto cli = open_store(copy);
  const model::Document& expected = cli.history().current();
  auto projected = history.state_at(changes + 1);
  auto painted = history.state_at(changes + 2);
  REQUIRE(projected.has_value());
  REQUIRE(painted.has_value());
  REQUIRE(projected->masks().size() == 2);
  for (const auto& f : start.frames()) {
    REQUIRE(projected->mask(f.id) != nullptr);
    REQUIRE(expected.mask(f.id) != nullptr);
    CHECK(projected->mask(f.id)->content_hash() == expected.mask(f.id)->content_hash());
  }
  const model::FrameId frame0 = start.frames()[0].id;
  const model::Mask& was = *projected->mask(frame0);
  const model::Mask& stroked = *painted->mask(frame0);
  // The stroke ran across the middle row from a quarter to three quarters of the width.
  CHECK(stroked.at(was.width() / 2, was.height() / 2) == brush);
  CHECK(stroked.at(was.width() * 3 / 8, was.height() / 2) == brush);
  CHECK(stroked.at(was.width() / 2, was.height() / 8) == was.at(was.width() / 2, was.height() / 8));  // far from it
  CHECK(stroked.content_hash() != was.content_hash());
  // Undo restored the projected mask exactly; the other frame was never touched.
  auto undone = history.state_at(changes + 3);
  REQUIRE(undone.has_value());
  CHECK(undone->mask(frame0)->content_hash() == was.content_hash());
  CHECK(undone->mask(start.frames()[1].id)->content_hash() == projected->mask(start.frames()[1].id)->content_hash());
  // Aligned: the masks of `scenemark project --align`, in one more change.
  CHECK(history.changes()[changes + 3].title == "Project and align regions into frames");
  const auto cli_aligned = open_store(aligned_copy);
  std::size_t moved = 0;
  for (const auto& f : start.frames()) {
    const model::Mask* mine = history.current().mask(f.id);
    const model::Mask* theirs = cli_aligned.history().current().mask(f.id);
    REQUIRE(mine != nullptr);
    REQUIRE(theirs != nullptr);
    CHECK(mine->content_hash() == theirs->content_hash());
    moved += mine->content_hash() != projected->mask(f.id)->content_hash();
  }
  MESSAGE(moved << " of " << start.frames().size() << " frames changed by the alignment");
}

TEST_CASE("APP-14 FR2D-51: the 2D panel relinks a copied document's frames to their image folder, one change, as the CLI does") {
  testing::TempDir dir;
  const auto gen = dir.path() / "gen";
  auto g = scenemark({"--quiet", "generate", "--seed", "2", "--vertices", "12000", "--frames", "2", "--width", "160",
                      "--height", "120", "-o", gen.string()});
  REQUIRE_MESSAGE(g.exit_code == 0, g.err);
  std::filesystem::create_directories(dir.path() / "copy");
  const auto doc = dir.path() / "copy" / "scene.smk";
  std::filesystem::copy_file(gen / "ground_truth.smk", doc);
  const std::size_t changes = open_store(doc).history().changes().size();
  const auto path = dir.path() / "script.txt";
  std::ofstream(path) << "expect-changes " + std::to_string(changes) + "\n"
                         "tab frame\n"
                         "relink-images " + (dir.path() / "copy").string() + "\n"  // lacks the images: a dialog
                         "expect-error relink\n"
                         "relink-images " + gen.string() + "\n"
                         "expect-changes " + std::to_string(changes + 1) + "\n"
                         "expect-undo Relink frame images to " + gen.string() + "\n"
                         "quit\n";
  run_app(doc, path);
  const auto after = open_store(doc);
  REQUIRE(after.history().changes().size() == changes + 1);
  CHECK(after.history().current().metadata().at("image_root") == "../gen");
  auto projected = scenemark({"--quiet", "project", doc.string(), "--align"});
  CHECK_MESSAGE(projected.exit_code == 0, projected.err);
}
