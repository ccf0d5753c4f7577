// Hostile and careless use of the scenemark command (issue 23, items 1–7): text with NUL bytes,
// damaged journal headers, leftover journals, copies after an edit, temporaries of killed saves,
// frames whose images moved, and crafted files that would claim gigabytes. Each case is the
// issue's reproduction; each cites its rule.
#include <doctest/doctest.h>

#include <fstream>

#include "format/atomic_file.hpp"
#include "format/document_file.hpp"
#include "format/document_store.hpp"
#include "format/mesh_io.hpp"
#include "format/oplog.hpp"
#include "tests/support/crafted_documents.hpp"
#include "tests/cli/grid_scene.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

using testing::scenemark;
using Scene = testing::GridScene;

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Commits `n` metadata changes through the library without saving: a journal beside the file,
// as the app leaves one during a session.
void journal_changes(const std::string& doc, int n) {
  auto store = format::DocumentStore::open(doc, format::OpenMode::write);
  REQUIRE(store);
  for (int i = 0; i < n; ++i)
    REQUIRE(store->edit(testing::meta("journaled"), [&](ops::ChangeBuilder& b) {
      return b.set_metadata("k" + std::to_string(i), "v");
    }));
}

std::size_t change_count(const std::string& doc) {
  auto store = format::DocumentStore::open(doc, format::OpenMode::read);
  REQUIRE_MESSAGE(store, store.error().what());
  return store->history().changes().size();
}

}  // namespace

TEST_CASE("CHG-5: labels load with a NUL byte in a name exits 4 naming it, and loses nothing") {
  Scene s;
  s.write("l.txt", std::string("sofa\nta\0ble\n\0\nlamp\n", 18));
  const std::string before = s.bytes(s.doc);
  auto r = scenemark({"labels", "load", s.doc, s.path("l.txt")});
  CHECK(r.exit_code == 4);
  CHECK_MESSAGE(has(r.err, "NUL byte"), r.err);
  CHECK_MESSAGE(has(r.err, "CHG-5"), r.err);
  CHECK(s.bytes(s.doc) == before);
  CHECK_FALSE(fs::exists(format::journal_path(s.doc)));
  CHECK(scenemark({"verify", s.doc}).exit_code == 0);
  // The same file without the NUL lines loads whole.
  s.write("ok.txt", "sofa\ntable\nlamp\n");
  CHECK(scenemark({"--quiet", "labels", "load", s.doc, s.path("ok.txt")}).exit_code == 0);
  CHECK(has(scenemark({"labels", "list", s.doc}).out, "lamp"));
}

TEST_CASE("CHG-5: apply with \\u0000 in a name, note, key, value, title or author exits 4 and records nothing") {
  Scene s;
  const std::string nul("a\0b", 3);
  std::vector<ops::Change> cases;
  for (int k = 0; k < 5; ++k) {
    ops::Change c;
    c.title = "t";
    if (k == 0) c.ops.push_back(ops::CreateLabel{model::Label{model::LabelId{7}, nul, {1, 2, 3}, std::nullopt, std::nullopt}});
    if (k == 1) c.ops.push_back(ops::SetMetadata{nul, std::nullopt, "v"});
    if (k == 2) c.ops.push_back(ops::SetMetadata{"key", std::nullopt, nul});
    if (k == 3) c.title = nul, c.ops.push_back(ops::SetMetadata{"key", std::nullopt, "v"});
    if (k == 4) c.author = nul, c.ops.push_back(ops::SetMetadata{"key", std::nullopt, "v"});
    cases.push_back(c);
  }
  const std::string before = s.bytes(s.doc);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    CAPTURE(k);
    {
      std::ofstream out(s.path("log.jsonl"));
      format::write_oplog(out, std::span(&cases[k], 1));
    }
    CHECK(has(s.bytes(s.path("log.jsonl")), "\\u0000"));
    auto r = scenemark({"apply", s.doc, s.path("log.jsonl")});
    CHECK(r.exit_code == 4);
    CHECK_MESSAGE(has(r.err, "NUL byte"), r.err);
    CHECK(s.bytes(s.doc) == before);
  }
}

TEST_CASE("CHG-5: a ScanNet aggregation label with \\u0000 is refused at import, no document is made") {
  testing::TempDir dir;
  const fs::path gen = dir.path() / "gen";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "8", "--vertices", "12000", "--frames", "0", "-o", gen.string()})
              .exit_code == 0);
  const std::string scan = (dir.path() / "scan").string();
  REQUIRE(scenemark({"--quiet", "export", "scannet", (gen / "ground_truth.smk").string(), "-o", scan}).exit_code == 0);
  const std::string aggregation = scan + "/scene.aggregation.json";
  std::string text = *format::read_file(aggregation);
  const auto key = text.find("\"label\"");
  REQUIRE(key != std::string::npos);
  const auto open = text.find('"', text.find(':', key));
  text.insert(open + 1, "a\\u0000b");
  std::ofstream(aggregation, std::ios::trunc | std::ios::binary) << text;
  const std::string out = (dir.path() / "out.smk").string();
  auto r = scenemark({"--quiet", "import", "scannet", scan, "-o", out, "--allow-unknown-labels"});
  CHECK(r.exit_code == 4);
  CHECK_MESSAGE(has(r.err, "NUL byte"), r.err);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("FMT-45: one damaged byte in the journal's header does not lock the user out") {
  Scene s;
  journal_changes(s.doc, 3);
  const std::string journal = format::journal_path(s.doc).string();
  std::string j = s.bytes(journal);
  j[3] = 'X';  // printf X | dd of=doc.smk.journal bs=1 seek=3 conv=notrunc
  std::ofstream(journal, std::ios::binary | std::ios::trunc) << j;

  auto info = scenemark({"info", s.doc});
  CHECK_MESSAGE(info.exit_code == 0, info.err);
  CHECK_MESSAGE(has(info.err, "journal header damaged"), info.err);
  CHECK(has(info.err, "3 intact record(s)"));
  CHECK(change_count(s.doc) == 4);  // the import and the three recovered changes

  // A writer folds what was recovered into the file, sets the journal aside and says so.
  auto edit = scenemark({"labels", "create", s.doc, "chair"});
  CHECK_MESSAGE(edit.exit_code == 0, edit.err);
  CHECK_MESSAGE(has(edit.err, "set aside as " + journal + ".damaged"), edit.err);
  CHECK(fs::exists(journal + ".damaged"));
  CHECK_FALSE(fs::exists(journal));
  CHECK(change_count(s.doc) == 5);
  CHECK(scenemark({"verify", s.doc}).exit_code == 0);
  // Later commands keep mentioning the damaged journal left beside the document.
  CHECK(has(scenemark({"info", s.doc}).err, "damaged journal is kept beside the document"));
}

TEST_CASE("FMT-46: a new document at a name never deletes a leftover journal without a word") {
  Scene s;
  journal_changes(s.doc, 2);
  fs::rename(s.doc, s.path("other.smk"));  // mv doc.smk other.smk: the journal stays
  const std::string journal = format::journal_path(s.doc).string();
  const std::string kept = s.bytes(journal);
  auto refused = scenemark({"--quiet", "import", s.mesh, "-o", s.doc});
  CHECK(refused.exit_code == 4);
  CHECK_MESSAGE(has(refused.err, "left from an earlier document"), refused.err);
  CHECK_FALSE(fs::exists(s.doc));
  CHECK(s.bytes(journal) == kept);

  auto forced = scenemark({"--quiet", "import", s.mesh, "-o", s.doc, "--force"});
  CHECK_MESSAGE(forced.exit_code == 0, forced.err);
  CHECK_MESSAGE(has(forced.err, "set aside as " + journal + ".replaced"), forced.err);
  CHECK(s.bytes(journal + ".replaced") == kept);
  CHECK(change_count(s.doc) == 1);  // the new document holds nothing of the old journal
}

TEST_CASE("CLI-20: cp doc.smk copy.smk after a CLI edit copies the edit") {
  Scene s;
  const std::string before = s.bytes(s.doc);
  REQUIRE(scenemark({"--quiet", "labels", "create", s.doc, "chair"}).exit_code == 0);
  CHECK_FALSE(fs::exists(format::journal_path(s.doc)));
  CHECK(s.bytes(s.doc) != before);
  fs::copy_file(s.doc, s.path("copy.smk"));
  CHECK(has(scenemark({"labels", "list", s.path("copy.smk")}).out, "chair"));
  CHECK(has(scenemark({"info", s.path("copy.smk")}).out, "0 changes not yet saved"));
  // undo, redo, apply, frames add and segment end the same way.
  REQUIRE(scenemark({"--quiet", "undo", s.doc}).exit_code == 0);
  CHECK_FALSE(fs::exists(format::journal_path(s.doc)));
  REQUIRE(scenemark({"--quiet", "segment", s.doc}).exit_code == 0);
  CHECK_FALSE(fs::exists(format::journal_path(s.doc)));
  CHECK(change_count(s.doc) == 4);
}

TEST_CASE("FMT-47: temporaries of killed saves are removed by the next writer and reported") {
  Scene s;
  const std::string temp = s.path(".room.smk.tmp123456");
  s.write(".room.smk.tmp123456", s.bytes(s.doc));
  auto info = scenemark({"info", s.doc});
  CHECK(info.exit_code == 0);
  CHECK_MESSAGE(has(info.err, "temporary file(s) of an interrupted save found"), info.err);
  CHECK(fs::exists(temp));
  auto edit = scenemark({"labels", "create", s.doc, "chair"});
  CHECK(edit.exit_code == 0);
  CHECK_MESSAGE(has(edit.err, "temporary file(s) of an interrupted save removed"), edit.err);
  CHECK_FALSE(fs::exists(temp));
  // Another document's temporaries are not this one's.
  s.write(".roomy.smk.tmp1", "x");
  CHECK_FALSE(has(scenemark({"info", s.doc}).err, "temporary"));
}

TEST_CASE("FR2D-51: frames relink points a copied document's frames at their images again, as one change") {
  testing::TempDir dir;
  const fs::path gen = dir.path() / "gen";
  REQUIRE(scenemark({"--quiet", "generate", "--seed", "4", "--vertices", "12000", "--frames", "2", "--width", "64",
                     "--height", "48", "-o", gen.string()})
              .exit_code == 0);
  fs::create_directories(dir.path() / "elsewhere");
  const std::string copy = (dir.path() / "elsewhere" / "scene.smk").string();
  fs::copy_file(gen / "ground_truth.smk", copy);
  auto lost = scenemark({"--quiet", "project", copy, "--align"});
  CHECK(lost.exit_code != 0);
  CHECK_MESSAGE(has(lost.err, "frame"), lost.err);

  auto missing = scenemark({"--quiet", "frames", "relink", copy, "--images", (dir.path() / "elsewhere").string()});
  CHECK(missing.exit_code == 4);
  CHECK_MESSAGE(has(missing.err, "is not in"), missing.err);

  const std::size_t changes = change_count(copy);
  auto relinked = scenemark({"frames", "relink", copy, "--images", gen.string()});
  CHECK_MESSAGE(relinked.exit_code == 0, relinked.err);
  CHECK(has(relinked.out, "../gen"));
  CHECK(change_count(copy) == changes + 1);
  auto projected = scenemark({"--quiet", "project", copy, "--align"});
  CHECK_MESSAGE(projected.exit_code == 0, projected.err);
  // The relink is an ordinary change: undo takes it back.
  REQUIRE(scenemark({"--quiet", "undo", copy}).exit_code == 0);  // the projection
  REQUIRE(scenemark({"--quiet", "undo", copy}).exit_code == 0);  // the relink
  CHECK(scenemark({"--quiet", "project", copy, "--align"}).exit_code != 0);
}

TEST_CASE("FMT-5 FMT-6 FMT-7: crafted files of a few KB are refused by verify without the memory they claim") {
  Scene s;
  const auto image = *format::read_file(s.doc);
  const auto bytes = std::as_bytes(std::span(image.data(), image.size()));
  auto base = testing::stored_sections(bytes);
  auto write = [&](const std::string& name, const std::vector<std::byte>& file) {
    std::ofstream(s.path(name), std::ios::binary).write(reinterpret_cast<const char*>(file.data()),
                                                        static_cast<std::streamsize>(file.size()));
    return s.path(name);
  };
  auto replaced = [&](std::uint32_t kind, const std::vector<std::byte>& message) {
    auto sections = base;
    for (auto& sec : sections)
      if (sec.kind == kind) sec = {kind, testing::zstd_frame(message), message.size()};
    return testing::crafted_file(sections);
  };
  // 64 table entries naming one section (the 1.85 GB file).
  std::vector<testing::CraftedEntry> entries;
  std::vector<std::byte> body;
  for (const auto& sec : base) {
    entries.push_back({sec.kind, body.size(), sec.stored.size(), sec.raw_size});
    body.insert(body.end(), sec.stored.begin(), sec.stored.end());
  }
  while (entries.size() < 64) entries.push_back({static_cast<std::uint32_t>(100 + entries.size()), 0, base[0].stored.size(), base[0].raw_size});
  std::vector<std::pair<std::string, std::string>> files = {
      {write("repeated.smk", testing::crafted_file(entries, body)), "overlaps"},
      {write("changes.smk", replaced(4, testing::empty_struct_list_message(2, 1, 4u << 20))), "budget"},
      {write("segmentations.smk", replaced(2, testing::empty_struct_list_message(1, 0, 4u << 20))), "budget"},
  };
  {
    auto sections = base;
    std::vector<std::byte> noise(std::size_t{128} << 10);
    std::uint64_t x = 2463534242ull;
    for (auto& b : noise) x ^= x << 13, x ^= x >> 7, x ^= x << 17, b = static_cast<std::byte>(x);
    const std::uint64_t claimed = std::uint64_t{2} << 30;
    sections[0] = {sections[0].kind, testing::with_claimed_size(testing::zstd_frame(noise), claimed), claimed};
    files.push_back({write("claims.smk", testing::crafted_file(sections)), "cannot decompress"});
  }
  for (const auto& [file, expected] : files) {
    CAPTURE(file);
    CHECK(fs::file_size(file) < 256 * 1024);
    auto r = scenemark({"verify", file});
    CHECK(r.exit_code == 4);
    CHECK_MESSAGE(has(r.out + r.err, expected), (r.out + r.err));
    CHECK_MESSAGE(r.peak_rss_kib < 160 * 1024, r.peak_rss_kib);
  }
}

TEST_CASE("FMT-55, FMT-71: an OBJ whose mtllib names /dev/zero (through a link) imports at once, the library never read") {
  Scene s;
  // OpenMesh appends the library's name to the OBJ's folder: a link there stands for /dev/zero.
  s.write("dev_link.obj", "mtllib dev_zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  fs::create_symlink("/dev/zero", s.path("dev_zero"));
  auto linked = scenemark({"--quiet", "import", s.path("dev_link.obj"), "-o", s.path("link.smk")});
  CHECK_MESSAGE(linked.exit_code == 0, linked.err);
  CHECK(linked.peak_rss_kib < 160 * 1024);
  CHECK(fs::exists(s.path("link.smk")));
}
