#pragma once
// The merge-in-progress document (spec/format.md FMT-100 … FMT-105): a merge whose conflicts are
// not all resolved yet, kept so that it can be finished later (`merge --continue`) or dropped
// (`merge --abort`), like git's. It holds the three documents whole — continuing never depends on
// the input files, which may have moved or changed — the choices made so far with who made them,
// the conflicts as data, and the merged state so far (ours standing in where unresolved).

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ops/merge_history.hpp"

namespace sm::format {

struct MergeChoice {
  ops::Choice choice = ops::Choice::ours;
  std::string author;
  std::int64_t time_ms = 0;
};

struct MergeProgress {
  std::string output;       // where the finished merge is written
  std::string theirs_name;  // the other document as named (the merge change's title)
  std::optional<ops::Side> prefer;
  std::string started_by;
  std::int64_t started_ms = 0;
  std::map<std::string, MergeChoice> choices;  // by conflict id or unique prefix
  std::vector<ops::Conflict> conflicts;        // as the last run found them
  std::optional<ops::History> ours, theirs;  // always set in a loaded or saved one
  std::optional<ops::History> base;            // set when the base was a document of its own
  std::optional<ops::History> merged_so_far;   // written, never read back: for people and tools

  // The file images the three documents were read from, reused when the file is written again
  // (a resolution step re-encodes only what changed). Cleared whenever a history is replaced.
  std::shared_ptr<const std::vector<std::byte>> ours_image, theirs_image, base_image;
};

// Writes atomically (FMT-20): a reader sees the old file or the new one, never a mix; a kill at
// any moment loses nothing written before (FMT-102). Refuses to replace a file that is not a
// merge in progress.
Status save_merge_progress(const std::filesystem::path& path, const MergeProgress& progress);
// Reads and checks it all (FMT-103): a damaged or hostile file is an error naming the section.
Result<MergeProgress> load_merge_progress(const std::filesystem::path& path);
// The file's section table is whole and names a merge record (FMT-104: what --abort checks before
// it removes anything, so an ordinary document is never dropped).
bool is_merge_progress(const std::filesystem::path& path);

}  // namespace sm::format
