#include "ops/merge_review.hpp"

#include <algorithm>

namespace sm::ops {

Result<MergeReview> MergeReview::start(const History& ours, const History& theirs, ChangeMeta meta) {
  MergeReview review(ours, theirs, std::move(meta));
  SM_TRY(review.rerun());
  return review;
}

// The merge again with the picks in force: each pick a choice of its own, signed by its author.
Status MergeReview::rerun() {
  MergeOptions options;
  ChoiceAuthors authors;
  for (std::size_t s = 0; s < done_; ++s)
    for (const Pick& p : steps_[s]) {
      options.choices[p.conflict] = p.choice;
      authors[p.conflict] = {p.author, p.time_ms};
    }
  auto merged = merge_histories(ours_, theirs_, nullptr, options, meta_, authors);
  if (!merged) return merged.error();
  merge_ = std::move(*merged);
  return {};
}

Status MergeReview::pick(const std::string& conflict, Choice choice, const std::string& author, std::int64_t time_ms) {
  const auto it = std::find_if(conflicts().begin(), conflicts().end(), [&](const Conflict& c) { return c.id == conflict; });
  if (it == conflicts().end()) return Error(ErrorCode::not_found, "no conflict " + conflict + " in this merge");
  if (choice == Choice::base && !it->base_choosable)
    return Error(ErrorCode::invalid_argument, "base is not a choice for this conflict: the base holds no value for it");
  const auto undo_to = done_;
  steps_.resize(done_);  // a new pick drops the steps undone (as history's redo cursor, HIST-3)
  steps_.push_back({{conflict, choice, author, time_ms}});
  done_ = steps_.size();
  Status ok = rerun();
  if (!ok) {  // the merge refused the pick: it is not taken
    steps_.pop_back();
    done_ = undo_to;
    SM_TRY(rerun());
  }
  return ok;
}

Status MergeReview::pick_remaining(Choice choice, const std::string& author, std::int64_t time_ms) {
  std::vector<Pick> step;
  for (const Conflict& c : conflicts())
    if (!c.choice && (choice != Choice::base || c.base_choosable)) step.push_back({c.id, choice, author, time_ms});
  if (step.empty()) return Error(ErrorCode::precondition, "no conflict remains that this choice can resolve");
  steps_.resize(done_);
  steps_.push_back(std::move(step));
  done_ = steps_.size();
  return rerun();
}

Status MergeReview::undo() {
  if (!can_undo()) return Error(ErrorCode::precondition, "no pick to undo");
  --done_;
  return rerun();
}

Status MergeReview::redo() {
  if (!can_redo()) return Error(ErrorCode::precondition, "no pick to redo");
  ++done_;
  return rerun();
}

ConflictFocus MergeReview::focus(const std::string& id) const {
  ConflictFocus out;
  const auto it = std::find_if(conflicts().begin(), conflicts().end(), [&](const Conflict& c) { return c.id == id; });
  if (it == conflicts().end()) return out;
  const model::Document &o = ours_.current(), &t = theirs_.current();
  auto members = [](const model::Document& d, model::RegionId r) {
    std::vector<model::SupervertexIndex> svs;
    if (const auto* e = d.region(r)) svs.assign(e->supervertices.begin(), e->supervertices.end());
    return svs;
  };
  if (it->kind == "supervertex") {
    for (const auto s : it->elements) out.ours.push_back(static_cast<model::SupervertexIndex>(s));
    out.theirs = out.ours;
  } else if (it->kind == "region") {
    const model::RegionId r{std::stoull(it->entity.substr(std::string("region ").size()), nullptr, 16)};
    out.ours = members(o, r);
    out.theirs = members(t, r);
  } else if (it->kind.starts_with("label")) {
    // A label's conflict shows the regions that carry it on each side.
    for (const auto* side : {&o, &t})
      for (const auto& [rid, e] : side->regions()) {
        const model::Label* l = side->label(e.annotation.label);
        if (!l || it->entity.find(l->name) == std::string::npos) continue;
        auto& into = side == &o ? out.ours : out.theirs;
        into.insert(into.end(), e.supervertices.begin(), e.supervertices.end());
      }
  }
  std::sort(out.ours.begin(), out.ours.end());
  std::sort(out.theirs.begin(), out.theirs.end());
  if (!o.is_segmented()) return out;
  // Bounds: the vertices of both parts, found through one pass over the segmentation.
  std::vector<bool> wanted(o.supervertex_count(), false);
  for (const auto* part : {&out.ours, &out.theirs})
    for (const auto s : *part)
      if (s < wanted.size()) wanted[s] = true;
  const auto& seg = *o.segmentation();
  const auto& positions = o.mesh().positions();
  for (std::size_t v = 0; v < o.mesh().vertex_count(); ++v)
    if (wanted[seg.supervertex_of(static_cast<model::VertexIndex>(v))]) out.bounds.extend(positions[v]);
  return out;
}

}  // namespace sm::ops
