#pragma once
// The journal beside a document (spec/format.md, FMT-40 …): every committed change is appended,
// length- and checksum-framed and fsynced, before the command that made it returns. Opening
// replays its valid prefix; a torn tail (a record cut short by a crash) is reported and cut off
// by the next writer.

#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "ops/change.hpp"

namespace sm::format {

std::filesystem::path journal_path(const std::filesystem::path& document);

struct JournalContents {
  model::Uuid base_head;                  // the document's head when the journal began
  std::vector<ops::Change> changes;       // the valid prefix, in order
  std::uint64_t valid_bytes = 0;          // where the valid prefix ends
  std::optional<std::uint64_t> torn_at;   // offset of the first bad record, if any
  std::string torn_reason;
  std::string header_problem;             // non-empty: the header is damaged (FMT-45); records still read
};

// Parses a journal image. Damaged records end the prefix; a damaged header is reported in
// `header_problem` and the records after it are still read (FMT-45). Only a newer version is an error.
Result<JournalContents> decode_journal(std::span<const std::byte> image);
// Reads the journal of `document`; an absent journal is empty contents.
Result<JournalContents> read_journal(const std::filesystem::path& document);

class JournalWriter {
 public:
  // Opens (creating with `base_head` when absent) the journal of `document` for appending,
  // cutting off a torn tail first.
  static Result<JournalWriter> open(const std::filesystem::path& document, const model::Uuid& base_head);
  JournalWriter(JournalWriter&& other) noexcept;
  JournalWriter& operator=(JournalWriter&& other) noexcept;
  ~JournalWriter();

  // Appends `change` and fsyncs; when this returns ok the change survives a crash.
  Status append(const ops::Change& change);
  std::uint64_t size() const { return size_; }

 private:
  JournalWriter(int fd, std::filesystem::path path, std::uint64_t size) : fd_(fd), path_(std::move(path)), size_(size) {}
  int fd_ = -1;
  std::filesystem::path path_;
  std::uint64_t size_ = 0;
};

// Encodes one journal record (frame included), as append writes it.
std::vector<std::byte> encode_journal_record(const ops::Change& change);
std::vector<std::byte> encode_journal_header(const model::Uuid& base_head);

}  // namespace sm::format
