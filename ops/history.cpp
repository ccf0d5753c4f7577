#include "ops/history.hpp"

#include <algorithm>
#include <string>
#include <unordered_map>

namespace sm::ops {

History::History(model::Document base, UuidGenerator ids, std::size_t checkpoint_interval)
    : base_(base), current_(std::move(base)), checkpoint_interval_(checkpoint_interval ? checkpoint_interval : 1),
      ids_(ids) {}

Result<History> History::replayed(model::Document base, std::vector<Change> changes, UuidGenerator ids,
                                  std::size_t checkpoint_interval) {
  History history(std::move(base), ids, checkpoint_interval);
  for (std::size_t i = 0; i < changes.size(); ++i) {
    auto committed = history.commit(std::move(changes[i]));
    if (!committed) return committed.error().within("change " + std::to_string(i));
  }
  return history;
}

Result<History> History::restored(model::Document base, std::vector<Change> changes, model::Document current,
                                  UuidGenerator ids, std::size_t checkpoint_interval) {
  History history(std::move(base), ids, checkpoint_interval);
  for (std::size_t i = 0; i < changes.size(); ++i) {
    const Change& c = changes[i];
    if (c.id.is_nil() || history.index_of_.contains(c.id))
      return Error(ErrorCode::corrupt_data, "change id " + c.id.to_string() + " is nil or repeated", "change " + std::to_string(i));
    if (c.parent != history.head())
      return Error(ErrorCode::corrupt_data, "change " + c.id.to_string() + " does not follow the change before it",
                   "change " + std::to_string(i));
    if (Status ok = check_resolutions(c); !ok) return Error(ErrorCode::corrupt_data, ok.error().message, "change " + std::to_string(i));
    history.index_of_.emplace(c.id, i);
    history.changes_.push_back(std::move(changes[i]));
    history.track_undo_state(i);
  }
  history.current_ = std::move(current);
  if (!history.changes_.empty()) history.checkpoints_.emplace(history.changes_.size(), history.current_);
  return history;
}

Result<const Change*> History::commit(Change change) {
  if (change.id.is_nil()) return Error(ErrorCode::invalid_argument, "change has a nil id");
  if (index_of_.contains(change.id))
    return Error(ErrorCode::already_exists, "change " + change.id.to_string() + " is already in the history");
  if (change.parent != head())
    return Error(ErrorCode::conflict, "change " + change.id.to_string() + " follows " + change.parent.to_string() +
                                          ", but the head is " + head().to_string());
  SM_TRY(apply_change(current_, change));
  record(std::move(change));
  return &changes_.back();
}

Result<const Change*> History::edit(const ChangeMeta& meta, const std::function<Status(ChangeBuilder&)>& edit) {
  SM_TRY(check_change_text(meta.author, meta.title, meta.gesture));  // CHG-5
  const Uuid id = ids_.next();
  ChangeBuilder builder(current_, id);
  Status status = edit(builder);
  if (!status) {
    builder.rollback();
    return status.error();
  }
  ChangeMeta named = meta;
  if (builder.title()) {  // OP-30: the title the command gave once it knew what it touched
    named.title = *builder.title();
    if (Status s = check_change_text(named.author, named.title, named.gesture); !s) {
      builder.rollback();
      return s.error();
    }
  }
  std::vector<Op> ops = builder.finish();
  if (ops.empty()) return static_cast<const Change*>(nullptr);
  record(make_change(named, id, std::move(ops)));
  return &changes_.back();
}

Change History::make_change(const ChangeMeta& meta, Uuid id, std::vector<Op> ops) const {
  Change c;
  c.id = id;
  c.parent = head();
  c.author = meta.author;
  c.time_ms = meta.time_ms;
  c.title = meta.title;
  c.gesture = meta.gesture;
  c.ops = std::move(ops);
  return c;
}

void History::record(Change change) {
  index_of_.emplace(change.id, changes_.size());
  changes_.push_back(std::move(change));
  track_undo_state(changes_.size() - 1);
  // A checkpoint is a document copy: take one only once the changes since the last one hold
  // at least as many bytes as the copy would, so checkpoints never outweigh the changes.
  bytes_since_checkpoint_ += ops::memory_bytes(changes_.back());
  const std::size_t last = checkpoints_.empty() ? 0 : checkpoints_.rbegin()->first;
  if (changes_.size() - last >= checkpoint_interval_ && bytes_since_checkpoint_ >= current_.mutable_state_bytes()) {
    checkpoints_.insert_or_assign(changes_.size(), current_);
    bytes_since_checkpoint_ = 0;
  }
}

void History::track_undo_state(std::size_t index) {
  const Change& c = changes_[index];
  auto step_ids = [&](const Step& step) {
    std::vector<Uuid> ids;
    for (std::size_t i : step) ids.push_back(changes_[i].id);
    return ids;
  };
  if (!c.undoes.empty()) {
    if (!undo_stack_.empty() && step_ids(undo_stack_.back()) == c.undoes) {
      undo_stack_.pop_back();
      redo_stack_.push_back({index});
      return;
    }
    if (!redo_stack_.empty() && step_ids(redo_stack_.back()) == c.undoes) {
      redo_stack_.pop_back();
      undo_stack_.push_back({index});
      return;
    }
    // An undo whose target is not at hand (merged from elsewhere) is an ordinary change here.
  }
  const bool continues_gesture = !c.gesture.empty() && c.undoes.empty() && !undo_stack_.empty() &&
                                 undo_stack_.back().back() + 1 == index && changes_[index - 1].gesture == c.gesture &&
                                 changes_[index - 1].undoes.empty();
  if (continues_gesture)
    undo_stack_.back().push_back(index);
  else
    undo_stack_.push_back({index});
  redo_stack_.clear();
}

std::string History::undo_title() const { return can_undo() ? changes_[undo_stack_.back().front()].title : ""; }

std::string History::redo_title() const {
  if (!can_redo()) return "";
  const Change& undo_change = changes_[redo_stack_.back().front()];
  // HIST-2: the title of the change that undo reverted (a redo redoes it), by id.
  if (!undo_change.undoes.empty())
    if (auto it = index_of_.find(undo_change.undoes.front()); it != index_of_.end()) return changes_[it->second].title;
  return "Redo " + undo_change.title;
}

Result<const Change*> History::revert_step(const ChangeMeta& meta, std::vector<Step>& from) {
  const Step step = from.back();
  std::vector<Op> ops;
  std::vector<Uuid> undoes;
  for (auto it = step.rbegin(); it != step.rend(); ++it) {
    auto inverse = inverse_ops(changes_[*it].ops);
    ops.insert(ops.end(), std::make_move_iterator(inverse.begin()), std::make_move_iterator(inverse.end()));
  }
  for (std::size_t i : step) undoes.push_back(changes_[i].id);
  Change c = make_change(meta, ids_.next(), std::move(ops));
  c.gesture.clear();
  c.undoes = std::move(undoes);
  SM_TRY(apply_change(current_, c));
  record(std::move(c));
  return &changes_.back();
}

Result<const Change*> History::undo(const ChangeMeta& meta) {
  if (!can_undo()) return Error(ErrorCode::precondition, "nothing to undo");
  ChangeMeta m = meta;
  if (m.title.empty()) m.title = "Undo " + undo_title();
  return revert_step(m, undo_stack_);
}

Result<const Change*> History::redo(const ChangeMeta& meta) {
  if (!can_redo()) return Error(ErrorCode::precondition, "nothing to redo");
  ChangeMeta m = meta;
  if (m.title.empty()) m.title = redo_title();
  return revert_step(m, redo_stack_);
}

std::vector<std::optional<std::size_t>> History::change_points() const {
  // Node i + 1 stands for the document right after change i, node 0 for the base. An undo or
  // redo change leads back to the document right before the first change it reverts, so those
  // two nodes are one document: union them, then every row of a point's class leads there.
  const std::size_t n = changes_.size();
  std::vector<std::size_t> parent(n + 1);
  for (std::size_t i = 0; i <= n; ++i) parent[i] = i;
  const auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::unordered_map<Uuid, std::size_t> index_of;
  for (std::size_t i = 0; i < n; ++i) index_of.emplace(changes_[i].id, i);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t first = n;
    for (const Uuid& id : changes_[i].undoes)
      if (auto it = index_of.find(id); it != index_of.end() && it->second < i) first = std::min(first, it->second);
    if (first < n) parent[find(i + 1)] = find(first);  // node `first` = right after change first − 1
  }
  // The points, each as the node of a document right after one change.
  std::unordered_map<std::size_t, std::size_t> point_of_class;
  const auto mark = [&](std::size_t node, std::size_t point) { point_of_class.emplace(find(node), point); };
  mark(n, current_point());
  for (std::size_t p = 1; p <= undo_stack_.size(); ++p) mark(undo_stack_[p - 1].back() + 1, p);
  if (!undo_stack_.empty()) mark(undo_stack_.front().front(), 0);
  for (std::size_t k = 1; k <= redo_stack_.size(); ++k) mark(redo_stack_[redo_stack_.size() - k].front(), current_point() + k);
  std::vector<std::optional<std::size_t>> points(n);
  for (std::size_t i = 0; i < n; ++i)
    if (auto it = point_of_class.find(find(i + 1)); it != point_of_class.end()) points[i] = it->second;
  return points;
}

Result<std::size_t> History::go_to(std::size_t point, const ChangeMeta& meta,
                                   const std::function<Status(const Change&)>& recorded) {
  if (point >= point_count())
    return Error(ErrorCode::out_of_range, "point " + std::to_string(point) + " is beyond the " +
                                              std::to_string(point_count()) + " points undo and redo reach");
  std::size_t appended = 0;
  while (current_point() != point) {
    auto step = current_point() > point ? undo(meta) : redo(meta);
    if (!step) return step.error().within("step " + std::to_string(appended + 1) + " towards point " + std::to_string(point));
    ++appended;
    if (recorded) SM_TRY(recorded(**step));
  }
  return appended;
}

Result<model::Document> History::state_at(std::size_t version) const {
  if (version > changes_.size())
    return Error(ErrorCode::out_of_range, "version " + std::to_string(version) + " is beyond the " +
                                              std::to_string(changes_.size()) + " changes");
  auto it = checkpoints_.upper_bound(version);
  std::size_t from = 0;
  model::Document doc = base_;
  if (it != checkpoints_.begin()) {
    --it;
    from = it->first;
    doc = it->second;
  }
  for (std::size_t i = from; i < version; ++i) {
    Status status = apply_change(doc, changes_[i]);
    if (!status) return status.error().within("change " + std::to_string(i));
  }
  return doc;
}

Result<model::Document> History::replay() const {
  model::Document doc = base_;
  for (std::size_t i = 0; i < changes_.size(); ++i) {
    Status status = apply_change(doc, changes_[i]);
    if (!status) return status.error().within("change " + std::to_string(i));
  }
  return doc;
}

std::size_t History::memory_bytes() const {
  std::size_t bytes = changes_.capacity() * sizeof(Change);
  for (const auto& c : changes_) bytes += ops::memory_bytes(c) - sizeof(Change);
  for (const auto& [v, doc] : checkpoints_) bytes += doc.mutable_state_bytes();
  return bytes;
}

}  // namespace sm::ops
