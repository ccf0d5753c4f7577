#pragma once
// Append-only history over a base document (spec/history.md). Nothing is ever lost: undo
// appends the inverse change, marked as undoing its target, so replay is a plain fold and
// another annotator sees an undo as an ordinary change. Redo undoes an undo.

#include <functional>
#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

#include "ops/change.hpp"
#include "ops/change_builder.hpp"
#include "ops/uuid_generator.hpp"

namespace sm::ops {

class History {
 public:
  static constexpr std::size_t kDefaultCheckpointInterval = 64;

  explicit History(model::Document base, UuidGenerator ids = UuidGenerator::random(),
                   std::size_t checkpoint_interval = kDefaultCheckpointInterval);
  // A history whose changes are replayed onto `base`; the error names the first bad change.
  static Result<History> replayed(model::Document base, std::vector<Change> changes,
                                  UuidGenerator ids = UuidGenerator::random(),
                                  std::size_t checkpoint_interval = kDefaultCheckpointInterval);

  // A history whose current state is already known (a file holds it): the undo stacks are
  // rebuilt from the changes without replaying them. The parent chain and ids are checked;
  // `verify` (replay) is the caller's to run when it wants proof that current follows.
  static Result<History> restored(model::Document base, std::vector<Change> changes, model::Document current,
                                  UuidGenerator ids = UuidGenerator::random(),
                                  std::size_t checkpoint_interval = kDefaultCheckpointInterval);

  const model::Document& base() const { return base_; }
  const model::Document& current() const { return current_; }
  const std::vector<Change>& changes() const { return changes_; }
  std::size_t version() const { return changes_.size(); }
  Uuid head() const { return changes_.empty() ? Uuid{} : changes_.back().id; }

  // Appends a recorded change (from a log, a journal, a merge). Its parent must be the head;
  // it is validated and applied all-or-nothing.
  Result<const Change*> commit(Change change);
  // Builds and commits a change with the builder; if `edit` fails or adds nothing, the
  // document is left as it was and nothing is recorded (an empty edit returns null).
  Result<const Change*> edit(const ChangeMeta& meta, const std::function<Status(ChangeBuilder&)>& edit);

  bool can_undo() const { return !undo_stack_.empty(); }
  bool can_redo() const { return !redo_stack_.empty(); }
  // The title of what undo / redo would revert (empty when nothing): undo's is the title of the
  // top step's first change; redo's is the title of the change the top redo step's undo change
  // reverted, found by its id (HIST-2), never parsed out of the undo's own title.
  std::string undo_title() const;
  std::string redo_title() const;
  Result<const Change*> undo(const ChangeMeta& meta);
  Result<const Change*> redo(const ChangeMeta& meta);

  // HIST-8: the points undo and redo lead through, numbered 0 … point_count() − 1: point p ≤
  // current_point() is the document with every undo step above the p-th undone; the points beyond
  // come from the redo stack, the next redo first. Each point is the document as it was right
  // after one change (or the base): `change_points()` says which change rows lead where.
  std::size_t current_point() const { return undo_stack_.size(); }
  std::size_t point_count() const { return undo_stack_.size() + redo_stack_.size() + 1; }
  // For every change (by index), the point whose document is the one right after it, when undo
  // and redo reach it; changes left behind (undone, then a new change cleared redo) have none.
  std::vector<std::optional<std::size_t>> change_points() const;
  // Undoes or redoes step by step until `point` is current; each step is an ordinary undo or
  // redo change (default titles when `meta.title` is empty), so nothing is lost and the jump
  // itself can be undone. `recorded` hears each appended change (the store journals it); if it
  // fails, the jump stops there. Returns the number of changes appended.
  Result<std::size_t> go_to(std::size_t point, const ChangeMeta& meta,
                            const std::function<Status(const Change&)>& recorded = {});

  // The document after the first `version` changes (seeks from the nearest checkpoint).
  Result<model::Document> state_at(std::size_t version) const;
  // Rebuilds the current document from the base alone, ignoring checkpoints.
  Result<model::Document> replay() const;

  // Bytes the history holds of its own: changes plus checkpoints' unshared state.
  std::size_t memory_bytes() const;
  std::size_t checkpoint_count() const { return checkpoints_.size(); }

 private:
  using Step = std::vector<std::size_t>;  // indices of changes undone as one step

  Change make_change(const ChangeMeta& meta, Uuid id, std::vector<Op> ops) const;
  void record(Change change);  // appends an already applied change
  void track_undo_state(std::size_t index);
  Result<const Change*> revert_step(const ChangeMeta& meta, std::vector<Step>& from);

  model::Document base_;
  model::Document current_;
  std::vector<Change> changes_;
  std::vector<Step> undo_stack_;  // steps that undo would revert, newest last
  std::vector<Step> redo_stack_;  // undo steps that redo would revert, newest last
  std::unordered_map<Uuid, std::size_t> index_of_;  // change id → its index
  std::map<std::size_t, model::Document> checkpoints_;  // version → state
  std::size_t checkpoint_interval_;  // at least this many changes between checkpoints
  std::size_t bytes_since_checkpoint_ = 0;
  UuidGenerator ids_;
};

}  // namespace sm::ops
