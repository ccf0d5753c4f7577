#include "format/document_store.hpp"

#include "format/writer_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>
#include <optional>
#include <unordered_set>

namespace sm::format {

namespace {

// `base`, else `base.1`, `base.2`, …: the first name not taken, so nothing set aside is
// ever overwritten.
std::filesystem::path free_name(const std::string& base) {
  std::error_code ec;
  if (!std::filesystem::exists(base, ec)) return base;
  for (int i = 1;; ++i) {
    std::string candidate = base + "." + std::to_string(i);
    if (!std::filesystem::exists(candidate, ec)) return candidate;
  }
}

Result<std::filesystem::path> set_journal_aside(const std::filesystem::path& document, const char* suffix) {
  const auto from = journal_path(document);
  const auto to = free_name(from.string() + suffix);
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (ec) return Error(ErrorCode::io, "cannot set aside the journal " + from.string() + ": " + ec.message());
  return to;
}

// Hidden temporaries of saves that were killed before their rename (FMT-20: `.NAME.tmpNNN`),
// and damaged journals set aside earlier (`NAME.journal.damaged…`), beside `document`.
void find_leftovers(const std::filesystem::path& document, JournalReport& report) {
  const std::filesystem::path dir = document.has_parent_path() ? document.parent_path() : std::filesystem::path(".");
  const std::string temp_prefix = "." + document.filename().string() + ".tmp";
  const std::string damaged_prefix = document.filename().string() + ".journal.damaged";
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.starts_with(temp_prefix) && name.size() > temp_prefix.size() &&
        name.find_first_not_of("0123456789", temp_prefix.size()) == std::string::npos)
      report.temporaries.push_back(it->path());
    else if (name.starts_with(damaged_prefix))
      report.damaged_journals.push_back(it->path());
  }
  std::sort(report.temporaries.begin(), report.temporaries.end());
  std::sort(report.damaged_journals.begin(), report.damaged_journals.end());
}

}  // namespace

std::vector<std::string> JournalReport::notices() const {
  std::vector<std::string> out;
  if (!problem.empty()) {
    std::string line = problem;
    if (!set_aside.empty())
      line += "; its intact changes were saved into the document and the journal set aside as " + set_aside.string();
    else if (replayed > 0)
      line += "; the " + std::to_string(replayed) + " intact changes before it are shown (the next edit or save keeps them)";
    out.push_back(line);
  } else if (!set_aside.empty()) {
    out.push_back("a journal left from an earlier document was set aside as " + set_aside.string());
  }
  for (const auto& d : damaged_journals)
    if (d != set_aside) out.push_back("a damaged journal is kept beside the document: " + d.string() + " (inspect or delete it)");
  if (!temporaries.empty())
    out.push_back(std::to_string(temporaries.size()) + " temporary file(s) of an interrupted save " +
                  (temporaries_removed ? "removed" : "found") + ", e.g. " + temporaries.front().string());
  return out;
}

DocumentStore::DocumentStore(std::filesystem::path path, ops::History history, OpenMode mode, int lock_fd,
                             StoredSections stored)
    : path_(std::move(path)), history_(std::move(history)), stored_(std::move(stored)), mode_(mode), lock_fd_(lock_fd) {}

DocumentStore::DocumentStore(DocumentStore&& o) noexcept
    : path_(std::move(o.path_)), history_(std::move(o.history_)), stored_(std::move(o.stored_)), mode_(o.mode_),
      lock_fd_(o.lock_fd_),
      journal_(std::move(o.journal_)), report_(std::move(o.report_)), journaled_(o.journaled_) {
  o.lock_fd_ = -1;
}

DocumentStore& DocumentStore::operator=(DocumentStore&& o) noexcept {
  if (this != &o) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    path_ = std::move(o.path_);
    history_ = std::move(o.history_);
    stored_ = std::move(o.stored_);
    mode_ = o.mode_;
    lock_fd_ = o.lock_fd_;
    journal_ = std::move(o.journal_);
    report_ = std::move(o.report_);
    journaled_ = o.journaled_;
    o.lock_fd_ = -1;
  }
  return *this;
}

DocumentStore::~DocumentStore() {
  journal_.reset();
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

Result<DocumentStore> DocumentStore::open(const std::filesystem::path& path, OpenMode mode, const ReadOptions& read) {
  std::optional<WriterLock> lock;
  if (mode == OpenMode::write) {
    auto taken = WriterLock::take(path);
    if (!taken) return taken.error();
    lock = std::move(*taken);
  }
  auto fail = [&](Error e) {
    if (lock) lock->abandon();
    return e;
  };
  auto document = read_document(path, read);
  if (!document) return fail(document.error());
  auto journal = read_journal(path);
  if (!journal) return fail(journal.error());

  DocumentStore store(path, std::move(document->history), mode, lock ? lock->release_fd() : -1, std::move(document->stored));
  std::unordered_set<model::Uuid> saved;
  for (const auto& c : store.history_.changes()) saved.insert(c.id);
  for (auto& change : journal->changes) {
    // A crash between the file's rename and the journal's removal leaves changes in both.
    if (saved.contains(change.id)) {
      ++store.report_.already_saved;
      continue;
    }
    const std::string id = change.id.to_string();
    auto committed = store.history_.commit(std::move(change));
    if (!committed) {
      store.report_.problem = "journaled change " + id + " does not apply: " + committed.error().what();
      break;
    }
    ++store.report_.replayed;
  }
  store.journaled_ = store.report_.replayed;
  store.report_.torn_at = journal->torn_at;
  const std::string journal_name = journal_path(path).string();
  if (!journal->header_problem.empty()) {
    std::string problem = journal_name + ": " + journal->header_problem + "; " + std::to_string(journal->changes.size()) +
                          " intact record(s) after it recovered";
    store.report_.problem = store.report_.problem.empty() ? problem : problem + "; " + store.report_.problem;
  }
  if (journal->torn_at && store.report_.problem.empty())
    store.report_.problem = journal_name + ": torn tail at offset " + std::to_string(*journal->torn_at) + " (" +
                            journal->torn_reason + ")";
  if (mode == OpenMode::write && !store.report_.problem.empty()) {
    // Fold what was good into the file first, then keep the damaged journal for inspection,
    // so new changes never follow a bad record. A crash between the two leaves the journal,
    // whose changes the file now holds: the next open skips them.
    SM_TRY(save_document(path, store.history_, {}, &store.stored_));
    auto aside = set_journal_aside(path, ".damaged");
    if (!aside) return aside.error();
    store.report_.set_aside = *aside;
    store.journaled_ = 0;
  }
  find_leftovers(path, store.report_);
  if (mode == OpenMode::write && !store.report_.temporaries.empty()) {
    // We hold the writer's lock, so no save of this document is running: each temporary is
    // a save that died before its rename, a copy of what the file and journal still hold.
    std::error_code ec;
    for (const auto& t : store.report_.temporaries) std::filesystem::remove(t, ec);
    store.report_.temporaries_removed = true;
  }
  return store;
}

Result<DocumentStore> DocumentStore::create(const std::filesystem::path& path, ops::History history, bool overwrite) {
  auto taken = WriterLock::take(path);
  if (!taken) return taken.error();
  WriterLock& lock = *taken;
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec)) {
    lock.abandon();
    return Error(ErrorCode::already_exists, path.string() + " exists (pass --force to replace it)");
  }
  // FMT-46: a journal at the new name holds edits of an earlier document (one moved away
  // without it, or the one being replaced): never deleted without a word.
  JournalReport report;
  if (std::filesystem::exists(journal_path(path), ec)) {
    if (!overwrite) {
      lock.abandon();
      return Error(ErrorCode::already_exists, journal_path(path).string() +
                                                  " is left from an earlier document and holds edits no file has; move it away "
                                                  "(or pass --force to set it aside)");
    }
    auto aside = set_journal_aside(path, ".replaced");
    if (!aside) {
      lock.abandon();
      return aside.error();
    }
    report.set_aside = *aside;
  }
  DocumentStore store(path, std::move(history), OpenMode::write, lock.release_fd());
  SM_TRY(store.save());
  store.report_ = std::move(report);
  return store;
}

std::uint64_t DocumentStore::journal_bytes() const {
  std::error_code ec;
  const auto size = std::filesystem::file_size(journal_path(path_), ec);
  return ec ? 0 : size;
}

Result<const ops::Change*> DocumentStore::journal(Result<const ops::Change*> committed) {
  if (!committed || *committed == nullptr) return committed;
  if (!journal_) {
    // The journal's base is the head the file holds: the change before this one.
    auto writer = JournalWriter::open(path_, (*committed)->parent);
    if (!writer) return writer.error();
    journal_.emplace(std::move(*writer));
  }
  SM_TRY(journal_->append(**committed));
  ++journaled_;
  return committed;
}

Result<const ops::Change*> DocumentStore::edit(const ops::ChangeMeta& meta,
                                               const std::function<Status(ops::ChangeBuilder&)>& edit) {
  SM_ASSERT(mode_ == OpenMode::write, "editing a document opened for reading");
  return journal(history_.edit(meta, edit));
}

Result<const ops::Change*> DocumentStore::commit(ops::Change change) {
  SM_ASSERT(mode_ == OpenMode::write, "editing a document opened for reading");
  return journal(history_.commit(std::move(change)));
}

Result<const ops::Change*> DocumentStore::undo(const ops::ChangeMeta& meta) {
  SM_ASSERT(mode_ == OpenMode::write, "editing a document opened for reading");
  return journal(history_.undo(meta));
}

Result<const ops::Change*> DocumentStore::redo(const ops::ChangeMeta& meta) {
  SM_ASSERT(mode_ == OpenMode::write, "editing a document opened for reading");
  return journal(history_.redo(meta));
}

Result<std::size_t> DocumentStore::go_to(std::size_t point, const ops::ChangeMeta& meta) {
  SM_ASSERT(mode_ == OpenMode::write, "editing a document opened for reading");
  return history_.go_to(point, meta, [this](const ops::Change& change) -> Status {
    auto journaled = journal(&change);
    if (!journaled) return journaled.error();
    return {};
  });
}

Status DocumentStore::save(const SaveOptions& options) {
  SM_ASSERT(mode_ == OpenMode::write, "saving a document opened for reading");
  SM_TRY(save_document(path_, history_, options, &stored_));
  // The file now holds every journaled change; a crash before this unlink is harmless
  // because opening skips journaled changes the file already has.
  journal_.reset();
  std::error_code ec;
  std::filesystem::remove(journal_path(path_), ec);
  if (ec) return Error(ErrorCode::io, "cannot remove " + journal_path(path_).string() + ": " + ec.message());
  journaled_ = 0;
  return {};
}

Status DocumentStore::save_if_journal_large() {
  std::error_code ec;
  const auto file = std::filesystem::file_size(path_, ec);
  const std::uint64_t journal = journal_bytes();
  if (journaled_ >= 256 || (!ec && journal > file / 4 && journal > (std::uint64_t{1} << 20))) return save();
  return {};
}

}  // namespace sm::format
