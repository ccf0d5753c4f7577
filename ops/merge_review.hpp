#pragma once
// Reviewing a merge conflict by conflict, as the app's Conflicts panel does (spec/merge.md MRG-80 …
// MRG-84): the other annotator's document against ours, the base found from the shared history;
// each pick (ours, theirs or base for one conflict, or one side for all that remain) is a step that
// can be undone and redone; once none remains the merge change is ready to commit. The picks are
// review state, like a selection: only the committed merge change is history (with every pick in
// its resolutions, HIST-40). No wxWidgets here.

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "ops/merge_history.hpp"

namespace sm::ops {

// What to frame for one conflict: the supervertices each side gives the entity (MRG-81).
struct ConflictFocus {
  std::vector<model::SupervertexIndex> ours, theirs;  // ascending
  Eigen::AlignedBox3f bounds;                         // of both sides' vertices; empty: nothing to show
};

class MergeReview {
 public:
  // Fails when the two share no history, or the merge itself fails.
  static Result<MergeReview> start(const History& ours, const History& theirs, ChangeMeta meta);

  const std::vector<Conflict>& conflicts() const { return merge_.merge.conflicts; }
  std::size_t remaining() const { return merge_.merge.unresolved; }
  bool ready() const { return merge_.history.has_value(); }

  // One pick, recorded now, by `author` (MRG-82). The conflict by its id.
  Status pick(const std::string& conflict, Choice choice, const std::string& author, std::int64_t time_ms);
  // One side for every conflict that has no choice yet: one step (MRG-83).
  Status pick_remaining(Choice choice, const std::string& author, std::int64_t time_ms);
  bool can_undo() const { return done_ > 0; }
  bool can_redo() const { return done_ < steps_.size(); }
  Status undo();
  Status redo();

  // The merge change to commit on ours (its parent is ours' head); set once nothing remains.
  const Change* merge_change() const { return ready() ? &merge_.history->changes().back() : nullptr; }

  ConflictFocus focus(const std::string& conflict) const;

 private:
  MergeReview(const History& ours, const History& theirs, ChangeMeta meta) : ours_(ours), theirs_(theirs), meta_(std::move(meta)) {}
  Status rerun();

  struct Pick {
    std::string conflict;
    Choice choice;
    std::string author;
    std::int64_t time_ms;
  };
  const History& ours_;
  const History& theirs_;
  ChangeMeta meta_;
  std::vector<std::vector<Pick>> steps_;  // each step one or more picks
  std::size_t done_ = 0;                  // steps_[0, done_) are in force
  HistoryMerge merge_;
};

}  // namespace sm::ops
