#include "ops/merge_history.hpp"

#include <set>

#include "ops/transition.hpp"
#include "ops/uuid_generator.hpp"

namespace sm::ops {

std::optional<std::size_t> shared_changes(const History& a, const History& b) {
  if (a.base().content_hash() != b.base().content_hash()) return std::nullopt;
  const auto& x = a.changes();
  const auto& y = b.changes();
  std::size_t n = 0;
  while (n < x.size() && n < y.size() && x[n].id == y[n].id) ++n;
  return n;
}

namespace {

// Every change id a history holds, top-level and inside its merge changes.
void collect_ids(const std::vector<Change>& changes, std::set<Uuid>& ids) {
  for (const Change& c : changes) {
    ids.insert(c.id);
    collect_ids(c.merged, ids);
  }
}

// MRG-32: how many of `theirs`' changes `ours` already holds — a shared prefix, or brought in by
// an earlier merge — counted as the longest prefix of theirs whose every change ours holds.
std::size_t held_prefix(const History& ours, const History& theirs) {
  std::set<Uuid> ids;
  collect_ids(ours.changes(), ids);
  std::size_t n = 0;
  while (n < theirs.changes().size() && ids.contains(theirs.changes()[n].id)) ++n;
  return n;
}

}  // namespace

std::vector<Resolution> resolutions_of(const MergeResult& merge, const ChangeMeta& meta, const ChoiceAuthors& authors) {
  std::vector<Resolution> out;
  for (const Conflict& c : merge.conflicts) {
    if (!c.choice) continue;
    Resolution r{c.id, c.kind, c.entity, choice_name(*c.choice), c.by_prefer, meta.author, meta.time_ms};
    if (const auto it = authors.find(c.chosen_as); !c.chosen_as.empty() && it != authors.end()) {
      r.author = it->second.author;
      r.time_ms = it->second.time_ms;
    }
    out.push_back(std::move(r));
  }
  return out;
}

Result<HistoryMerge> merge_histories(const History& ours, const History& theirs, const History* base,
                                     const MergeOptions& options, const ChangeMeta& meta, const ChoiceAuthors& authors) {
  HistoryMerge out;
  std::optional<model::Document> base_state;
  std::size_t theirs_from = 0;  // theirs' changes from here on are what the merge brings in
  if (base) {
    base_state = base->current();
    const auto shared_with_theirs = shared_changes(*base, theirs);
    theirs_from = shared_with_theirs.value_or(0);
    out.ours_changes = ours.changes().size() - shared_changes(*base, ours).value_or(0);
  } else {
    const auto shared = shared_changes(ours, theirs);
    if (!shared)
      return Error(ErrorCode::invalid_argument,
                   "the two documents share no history (different bases): give the common base document as well");
    // The base: theirs as far as ours already holds it (their shared prefix, or more when an
    // earlier merge brought theirs' changes in).
    const std::size_t held = std::max(*shared, held_prefix(ours, theirs));
    auto state = held > *shared ? theirs.state_at(held) : ours.state_at(*shared);
    if (!state) return state.error();
    base_state = std::move(*state);
    theirs_from = held;
    out.ours_changes = ours.changes().size() - *shared;
  }
  out.theirs_changes = theirs.changes().size() - std::min(theirs_from, theirs.changes().size());
  auto merged = merge3(*base_state, ours.current(), theirs.current(), options);
  if (!merged) return merged.error();
  out.merge = std::move(*merged);
  if (!out.merge.merged) return out;

  History history = ours;
  if (out.theirs_changes == 0 && out.merge.merged->content_hash() == ours.current().content_hash()) {
    out.up_to_date = true;
    out.history = std::move(history);
    return out;
  }
  Change change;
  change.id = UuidGenerator::random().next();
  change.parent = history.head();
  change.author = meta.author;
  change.time_ms = meta.time_ms;
  change.title = meta.title;
  change.merge_parent = theirs.head();
  change.merged.assign(theirs.changes().begin() + static_cast<std::ptrdiff_t>(theirs_from), theirs.changes().end());
  change.resolutions = resolutions_of(out.merge, meta, authors);
  if (Status recorded = commit_transition(history, std::move(change), *out.merge.merged, "recording the merge change"); !recorded)
    return recorded.error();
  out.history = std::move(history);
  return out;
}

}  // namespace sm::ops
