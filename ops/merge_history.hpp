#pragma once
// Merging whole histories (spec/merge.md MRG-30 … MRG-33): find what two annotators share, merge
// their documents three-way, and record the result as a merge change with two parents that keeps
// the other side's changes — so undo, log and blame go on working.

#include <map>
#include <optional>

#include "ops/history.hpp"
#include "ops/merge.hpp"

namespace sm::ops {

// How many changes two histories share: the length of their common prefix of change ids
// (histories are append-only, so what both have is a prefix of each). nullopt when their bases
// differ (they never shared anything).
std::optional<std::size_t> shared_changes(const History& a, const History& b);

struct HistoryMerge {
  MergeResult merge;
  std::optional<History> history;  // ours plus the merge change; set when merge.merged is
  std::size_t ours_changes = 0, theirs_changes = 0;  // each side's changes past the base
  bool up_to_date = false;  // theirs has nothing ours lacks: no merge change recorded
};

// Who made a per-conflict choice and when (HIST-40), by the key of MergeOptions::choices; a
// choice without one is the merge's own author's, at the merge's time.
struct ChoiceAuthor {
  std::string author;
  std::int64_t time_ms = 0;
};
using ChoiceAuthors = std::map<std::string, ChoiceAuthor>;

// The resolutions a merge change records (HIST-40): one per resolved conflict.
std::vector<Resolution> resolutions_of(const MergeResult& merge, const ChangeMeta& meta, const ChoiceAuthors& authors);

// Three-way merge of `ours` and `theirs`. The base is `base.current()` when given, else their
// common ancestor (an error if they share no history). The merge change follows ours' head,
// names theirs' head as its second parent, and carries theirs' changes past the base.
Result<HistoryMerge> merge_histories(const History& ours, const History& theirs, const History* base,
                                     const MergeOptions& options, const ChangeMeta& meta,
                                     const ChoiceAuthors& authors = {});

}  // namespace sm::ops
