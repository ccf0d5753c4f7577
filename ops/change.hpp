#pragma once
// A Change is a transaction: an ordered list of ops, one undo step, one log record, one unit of
// diff and merge. Applying it is all-or-nothing.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "model/ids.hpp"
#include "ops/op.hpp"

namespace sm::ops {

using model::Uuid;

// Who, when and why: what a caller says about a change it is about to make.
struct ChangeMeta {
  std::string author;
  std::int64_t time_ms = 0;  // Unix time, milliseconds
  std::string title;         // "Merge 4 regions"
  std::string gesture;       // non-empty: consecutive changes with the same key undo as one step
};

// How one conflict of a merge was resolved, kept in the merge change (spec/history.md HIST-40):
// who chose what, and when.
struct Resolution {
  std::string conflict;  // the conflict's id (spec/merge.md MRG-50)
  std::string kind, entity;
  std::string choice;    // "ours", "theirs" or "base"
  bool by_prefer = false;  // chosen for all at once (--prefer), not for this conflict
  std::string author;
  std::int64_t time_ms = 0;

  bool operator==(const Resolution&) const = default;
};

struct Change {
  Uuid id;
  Uuid parent;               // id of the change this one follows; nil for the first
  std::string author;
  std::int64_t time_ms = 0;
  std::string title;
  std::string gesture;
  std::vector<Uuid> undoes;  // non-empty: this change is the undo of these changes (a gesture)
  std::vector<Op> ops;
  // A merge (spec/merge.md MRG-30): the head of the other side (its second parent) and the other
  // side's changes since the common ancestor, kept whole for blame. `ops` take the first parent's
  // state to the merged one; the merged changes are history, never re-applied.
  Uuid merge_parent;
  std::vector<Change> merged;
  std::vector<Resolution> resolutions;  // a merge change: every conflict it resolved (HIST-40)

  bool operator==(const Change&) const = default;
};

// Validates and applies the ops in order; if any op fails, the ops already applied are
// reverted and the document is exactly as before. The error names the op's position.
Status apply_change(model::Document& doc, const Change& change);

// CHG-5: every text a change carries (author, title, gesture; names, notes, paths, keys and
// values in its ops) is stored whole, so none may hold a NUL byte: such text is refused with an
// error naming the field and the byte, never cut. `field` names it in the error.
Status check_text(std::string_view text, std::string_view field);
// HIST-41: every resolution of a merge change names ours, theirs or base, its text as CHG-5.
Status check_resolutions(const Change& change);
// CHG-5 for a change's own fields (author, title, gesture); its ops are checked by validate().
Status check_change_text(std::string_view author, std::string_view title, std::string_view gesture);

// The ops that undo `ops`, in reverse order.
std::vector<Op> inverse_ops(const std::vector<Op>& ops);

std::size_t memory_bytes(const Change& change);

}  // namespace sm::ops
