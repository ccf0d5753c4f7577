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

  bool operator==(const Change&) const = default;
};

// Validates and applies the ops in order; if any op fails, the ops already applied are
// reverted and the document is exactly as before. The error names the op's position.
Status apply_change(model::Document& doc, const Change& change);

// CHG-5: every text a change carries (author, title, gesture; names, notes, paths, keys and
// values in its ops) is stored whole, so none may hold a NUL byte: such text is refused with an
// error naming the field and the byte, never cut. `field` names it in the error.
Status check_text(std::string_view text, std::string_view field);
// CHG-5 for a change's own fields (author, title, gesture); its ops are checked by validate().
Status check_change_text(std::string_view author, std::string_view title, std::string_view gesture);

// The ops that undo `ops`, in reverse order.
std::vector<Op> inverse_ops(const std::vector<Op>& ops);

std::size_t memory_bytes(const Change& change);

}  // namespace sm::ops
