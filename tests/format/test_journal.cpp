// The journal (FMT-40 …): framing, torn tails, and the store that replays it.
#include <doctest/doctest.h>

#include <fstream>

#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "tests/support/random_edits.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

struct Journaled {
  testing::TempDir dir;
  std::string doc = (dir.path() / "j.smk").string();
  std::vector<model::Uuid> ids;
  explicit Journaled(int changes) {
    REQUIRE(format::DocumentStore::create(doc, testing::segmented_grid(16, 16, 4, 2, 2, 7)).has_value());
    auto store = format::DocumentStore::open(doc, format::OpenMode::write);
    REQUIRE(store);
    testing::RandomEditor editor(8, 16, 16);
    while (static_cast<int>(ids.size()) < changes) {
      auto done = store->edit(testing::meta("edit"), [&](ops::ChangeBuilder& b) -> Status {
        editor.edit(b);
        return {};
      });
      REQUIRE(done);
      if (*done) ids.push_back((*done)->id);
    }
  }
  std::string journal() const { return *format::read_file(format::journal_path(doc)); }
  void write_journal(const std::string& bytes) const {
    std::ofstream(format::journal_path(doc), std::ios::binary | std::ios::trunc) << bytes;
  }
};

}  // namespace

TEST_CASE("FMT-40: opening replays every journaled change onto the saved file") {
  Journaled j(12);
  auto store = format::DocumentStore::open(j.doc, format::OpenMode::read);
  REQUIRE(store);
  CHECK(store->journal_report().replayed == 12);
  CHECK(store->history().head() == j.ids.back());
  CHECK(store->journal_report().problem.empty());
}

TEST_CASE("FMT-41: a journal cut at any offset keeps its whole records and reports the torn tail") {
  Journaled j(5);
  const std::string full = j.journal();
  auto whole = format::decode_journal(std::as_bytes(std::span(full.data(), full.size())));
  REQUIRE(whole);
  REQUIRE(whole->changes.size() == 5);
  std::size_t previous = 0;
  for (std::size_t n = 40; n < full.size(); ++n) {
    auto cut = format::decode_journal(std::as_bytes(std::span(full.data(), n)));
    REQUIRE(cut);
    CHECK(cut->changes.size() >= previous);  // the prefix only grows
    previous = cut->changes.size();
    for (std::size_t i = 0; i < cut->changes.size(); ++i) CHECK(cut->changes[i].id == j.ids[i]);
    if (cut->changes.size() < 5 && cut->valid_bytes != n) CHECK(cut->torn_at.has_value());
  }
  // A header cut short holds no change; anything else is a journal whose header is damaged
  // (FMT-45): reported, and only the records that frame and checksum themselves are read.
  for (std::size_t n = 0; n < 40; ++n) {
    auto cut = format::decode_journal(std::as_bytes(std::span(full.data(), n)));
    REQUIRE(cut);
    CHECK(cut->changes.empty());
  }
  const std::string other = "not a journal at all, but longer than a journal header is";
  auto not_one = format::decode_journal(std::as_bytes(std::span(other.data(), other.size())));
  REQUIRE(not_one);
  CHECK(not_one->header_problem.find("bad magic") != std::string::npos);
  CHECK(not_one->changes.empty());
}

TEST_CASE("FMT-41: a damaged record ends the valid prefix") {
  Journaled j(4);
  std::string data = j.journal();
  data[data.size() - 10] = static_cast<char>(data[data.size() - 10] ^ 1);
  auto contents = format::decode_journal(std::as_bytes(std::span(data.data(), data.size())));
  REQUIRE(contents);
  CHECK(contents->changes.size() == 3);
  CHECK(contents->torn_reason == "record checksum mismatch");
}

TEST_CASE("FMT-41: a writer opening a torn journal sets it aside, keeps its good prefix, and appends after it") {
  Journaled j(4);
  const std::string full = j.journal();
  j.write_journal(full.substr(0, full.size() - 3));
  {
    auto store = format::DocumentStore::open(j.doc, format::OpenMode::write);
    REQUIRE(store);
    CHECK(store->journal_report().replayed == 3);
    CHECK(store->journal_report().torn_at.has_value());
    CHECK(std::filesystem::exists(format::journal_path(j.doc).string() + ".damaged"));
    REQUIRE(store->edit(testing::meta("after"), [](ops::ChangeBuilder& b) { return b.set_metadata("after", "yes"); }));
  }
  auto reopened = format::DocumentStore::open(j.doc, format::OpenMode::read);
  REQUIRE(reopened);
  CHECK(reopened->journal_report().problem.empty());
  CHECK(reopened->history().current().metadata().at("after") == "yes");
  CHECK(reopened->history().changes().size() >= 4);
}

TEST_CASE("FMT-40: journaled changes the file already holds are skipped (a crash between save and unlink)") {
  Journaled j(3);
  const std::string journal = j.journal();
  {
    auto store = format::DocumentStore::open(j.doc, format::OpenMode::write);
    REQUIRE(store);
    REQUIRE(store->save().ok());
  }
  j.write_journal(journal);  // as if the unlink after the save never happened
  auto store = format::DocumentStore::open(j.doc, format::OpenMode::read);
  REQUIRE_MESSAGE(store.has_value(), testing::error_text(store));
  CHECK(store->journal_report().already_saved == 3);
  CHECK(store->journal_report().replayed == 0);
  CHECK(store->history().head() == j.ids.back());
}

TEST_CASE("FMT-43: a second writer is refused while the first holds the document") {
  Journaled j(1);
  auto first = format::DocumentStore::open(j.doc, format::OpenMode::write);
  REQUIRE(first);
  auto second = format::DocumentStore::open(j.doc, format::OpenMode::write);
  REQUIRE_FALSE(second);
  CHECK(second.error().code == ErrorCode::conflict);
  CHECK(second.error().message.find("being edited by another process") != std::string::npos);
  CHECK(format::DocumentStore::open(j.doc, format::OpenMode::read).has_value());
}

TEST_CASE("FMT-48: an open that fails leaves no lock file it made, one that was there stays") {
  testing::TempDir dir;
  const auto missing = dir.path() / "missing.smk";
  CHECK_FALSE(format::DocumentStore::open(missing, format::OpenMode::write));
  CHECK_FALSE(std::filesystem::exists(missing.string() + ".lock"));
  const auto damaged = dir.path() / "damaged.smk";
  std::ofstream(damaged, std::ios::binary) << "not a scenemark document";
  CHECK_FALSE(format::DocumentStore::open(damaged, format::OpenMode::write));
  CHECK_FALSE(std::filesystem::exists(damaged.string() + ".lock"));
  std::ofstream(damaged.string() + ".lock") << "";
  CHECK_FALSE(format::DocumentStore::open(damaged, format::OpenMode::write));
  CHECK(std::filesystem::exists(damaged.string() + ".lock"));
  // A document that opens keeps its lock file while it is edited (FMT-43).
  Journaled j(1);
  std::filesystem::remove(j.doc + ".lock");
  auto store = format::DocumentStore::open(j.doc, format::OpenMode::write);
  REQUIRE(store);
  CHECK(std::filesystem::exists(j.doc + ".lock"));
}

TEST_CASE("FMT-45: a journal with a damaged header still opens: its intact records are recovered and the damage reported") {
  Journaled j(4);
  std::string bytes = j.journal();
  for (std::size_t at : {std::size_t{3}, std::size_t{20}, std::size_t{33}}) {
    CAPTURE(at);
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    auto contents = format::decode_journal(std::as_bytes(std::span(damaged.data(), damaged.size())));
    REQUIRE(contents);
    CHECK(contents->header_problem.find("journal header damaged at offset 0") != std::string::npos);
    CHECK(contents->changes.size() == 4);
    CHECK_FALSE(contents->torn_at);
  }
  bytes[3] = 'X';
  j.write_journal(bytes);
  {
    auto reader = format::DocumentStore::open(j.doc, format::OpenMode::read);
    REQUIRE_MESSAGE(reader, testing::error_text(reader));
    CHECK(reader->journal_report().replayed == 4);
    CHECK(reader->journal_report().problem.find("bad magic") != std::string::npos);
    CHECK(reader->history().head() == j.ids.back());
    CHECK_FALSE(format::JournalWriter::open(j.doc, model::Uuid{}));  // never appended to
  }
  {
    auto writer = format::DocumentStore::open(j.doc, format::OpenMode::write);
    REQUIRE_MESSAGE(writer, testing::error_text(writer));
    CHECK(writer->journal_report().set_aside == format::journal_path(j.doc).string() + ".damaged");
    CHECK(writer->history().head() == j.ids.back());
  }
  auto saved = format::load_document(j.doc);  // the file itself now holds the recovered changes
  REQUIRE(saved);
  CHECK(saved->head() == j.ids.back());
}

TEST_CASE("FMT-41: a second damaged journal is set aside beside the first, never over it") {
  Journaled j(2);
  const std::string first = format::journal_path(j.doc).string() + ".damaged";
  for (int round = 0; round < 2; ++round) {
    {
      auto store = format::DocumentStore::open(j.doc, format::OpenMode::write);
      REQUIRE(store);
      REQUIRE(store->edit(testing::meta("x"), [&](ops::ChangeBuilder& b) {
        return b.set_metadata("round", std::to_string(round));
      }));
    }
    const std::string journal = j.journal();
    j.write_journal(journal.substr(0, journal.size() - 2));
    auto store = format::DocumentStore::open(j.doc, format::OpenMode::write);
    REQUIRE(store);
    CHECK(store->journal_report().set_aside == (round == 0 ? first : first + ".1"));
  }
  CHECK(std::filesystem::exists(first));
  CHECK(std::filesystem::exists(first + ".1"));
}
