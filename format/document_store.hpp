#pragma once
// A document on disk as an editing session sees it: the .smk file, its journal and its lock.
// Every change committed through the store is journaled before the call returns; opening
// replays the journal; save() folds the journal into the file (spec/format.md, FMT-40 …).

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "format/document_file.hpp"
#include "format/journal.hpp"

namespace sm::format {

enum class OpenMode { read, write };

// What opening (or creating) found beside the document; the CLI and the app tell the user
// (FMT-41, FMT-45 … FMT-47).
struct JournalReport {
  std::size_t replayed = 0;          // changes applied from the journal
  std::size_t already_saved = 0;     // journaled changes the file already held
  std::optional<std::uint64_t> torn_at;
  std::string problem;               // damaged header, torn tail or a change that did not apply
  std::filesystem::path set_aside;   // where a writer moved a damaged or leftover journal
  std::vector<std::filesystem::path> damaged_journals;  // `.journal.damaged*` files beside the document
  std::vector<std::filesystem::path> temporaries;       // hidden `.NAME.tmp*` files of interrupted saves
  bool temporaries_removed = false;  // a writer removed them (it holds the lock: no save is running)
  // One line per finding, for the user ("… set aside as …"); empty when all is well.
  std::vector<std::string> notices() const;
};

class DocumentStore {
 public:
  // Opens `path` and replays its journal. In write mode an exclusive lock is taken first:
  // a second writer gets an error naming the document.
  // `read` may defer the mesh's decoding to its first use (FMT-81).
  static Result<DocumentStore> open(const std::filesystem::path& path, OpenMode mode, const ReadOptions& read = {});
  // Writes `history` as a new document at `path` (refusing to replace one unless `overwrite`).
  static Result<DocumentStore> create(const std::filesystem::path& path, ops::History history, bool overwrite = false);

  DocumentStore(DocumentStore&&) noexcept;
  DocumentStore& operator=(DocumentStore&&) noexcept;
  ~DocumentStore();

  const std::filesystem::path& path() const { return path_; }
  const ops::History& history() const { return history_; }
  const JournalReport& journal_report() const { return report_; }
  std::uint64_t journal_bytes() const;
  std::size_t journaled_changes() const { return journaled_; }

  // Each of these commits one change and journals it before returning.
  Result<const ops::Change*> edit(const ops::ChangeMeta& meta, const std::function<Status(ops::ChangeBuilder&)>& edit);
  Result<const ops::Change*> commit(ops::Change change);
  Result<const ops::Change*> undo(const ops::ChangeMeta& meta);
  Result<const ops::Change*> redo(const ops::ChangeMeta& meta);
  // History::go_to, each undo or redo journaled as it is appended.
  Result<std::size_t> go_to(std::size_t point, const ops::ChangeMeta& meta);

  // Writes the file atomically with every change, then drops the journal.
  Status save(const SaveOptions& options = {});
  // Saves when the journal has grown past a fraction of the file (keeps opening fast).
  Status save_if_journal_large();

 private:
  DocumentStore(std::filesystem::path path, ops::History history, OpenMode mode, int lock_fd, StoredSections stored = {});
  Result<const ops::Change*> journal(Result<const ops::Change*> committed);

  std::filesystem::path path_;
  ops::History history_;
  StoredSections stored_;  // the file image this store read: its big sections are saved as stored (FMT-80)
  OpenMode mode_;
  int lock_fd_ = -1;
  std::optional<JournalWriter> journal_;
  JournalReport report_;
  std::size_t journaled_ = 0;
};

}  // namespace sm::format
