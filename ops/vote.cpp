#include "ops/vote.hpp"

#include <algorithm>
#include <set>

#include "ops/transition.hpp"
#include "ops/uuid_generator.hpp"

namespace sm::ops {

namespace {

using model::Document;
using model::DocumentParts;
using model::Label;
using model::LabelId;
using model::RegionAnnotation;
using model::RegionId;

std::string region_text(RegionId id) { return id == RegionId::none ? "none" : "region " + model::id_to_hex(raw(id)); }

// The value most voters gave, or none when two or more values share the highest count.
template <typename T>
std::optional<T> plurality(const std::vector<T>& votes) {
  std::optional<T> best;
  std::size_t best_count = 0;
  bool tied = false;
  for (std::size_t i = 0; i < votes.size(); ++i) {
    if (std::find(votes.begin(), votes.begin() + static_cast<std::ptrdiff_t>(i), votes[i]) !=
        votes.begin() + static_cast<std::ptrdiff_t>(i))
      continue;  // counted already
    const auto n = static_cast<std::size_t>(std::count(votes.begin(), votes.end(), votes[i]));
    if (n > best_count) {
      best = votes[i];
      best_count = n;
      tied = false;
    } else if (n == best_count) {
      tied = true;
    }
  }
  return tied ? std::nullopt : best;
}

class Voter {
 public:
  Voter(const Document& base, std::span<const Document* const> sides, const VoteOptions& options)
      : b_(base), sides_(sides), options_(options) {
    for (const auto& [name, c] : options.choices) matches_[name] = 0;
  }

  Result<VoteResult> run() {
    result_.annotators = sides_.size();
    SM_TRY(check_unvoted());
    DocumentParts parts = sides_[0]->to_parts();
    take_unvoted(parts);
    collect_labels(parts);
    vote_supervertices(parts);
    vote_regions(parts);
    for (const auto& [name, n] : matches_) {
      if (n > 1)
        return Error(ErrorCode::invalid_argument,
                     "the conflict id " + name + " names " + std::to_string(n) + " conflicts: give more of its digits");
      if (n == 0) result_.unmatched_choices.push_back(name);
    }
    if (error_) return *error_;
    if (result_.unresolved > 0) return std::move(result_);
    record_agreement(parts);
    auto doc = Document::assemble(std::move(parts));
    if (!doc) return doc.error().within("internal: the voted document breaks an invariant");
    result_.merged = std::move(*doc);
    return std::move(result_);
  }

 private:
  // MRG-63: frames, masks and metadata are not voted on; at most one annotator changed each, and
  // that one's stands.
  Status check_unvoted() {
    auto same = [&](const Document& d, const Document& e, int what) {
      return what == 0 ? d.frames() == e.frames() : what == 1 ? d.masks() == e.masks() : d.metadata() == e.metadata();
    };
    for (int what = 0; what < 3; ++what) {
      const Document* changed = nullptr;
      for (const Document* d : sides_) {
        if (same(*d, b_, what)) continue;
        if (changed && !same(*d, *changed, what))
          return Error(ErrorCode::invalid_argument,
                       std::string("two annotators changed the ") + (what == 0 ? "frames" : what == 1 ? "masks" : "metadata") +
                           " differently: a vote merges regions and labels only; merge those two documents three-way first",
                       "MRG-63");
        changed = d;
      }
      unvoted_from_[what] = changed ? changed : &b_;
    }
    return {};
  }

  void take_unvoted(DocumentParts& parts) const {
    parts.frames = unvoted_from_[0]->frames();
    parts.masks.assign(unvoted_from_[1]->masks().begin(), unvoted_from_[1]->masks().end());
    parts.metadata = unvoted_from_[2]->metadata();
  }

  // Labels by name over every side (MRG-62): two annotators who each made "chair" gave one label;
  // the first side's record (id, colour, classes) stands.
  void collect_labels(DocumentParts& parts) {
    std::set<std::string> names;
    for (const auto& l : parts.labels) names.insert(l.name);
    for (std::size_t k = 0; k < sides_.size(); ++k)
      for (const auto& [id, l] : sides_[k]->labels())
        if (names.insert(l.name).second) parts.labels.push_back(l);
    for (const auto& l : parts.labels) label_by_name_[l.name] = l.id;
  }

  std::optional<VoteChoice> decide(VoteTie t) {
    std::string values;
    for (const auto& v : t.values) values += v + '\x1e';
    t.id = conflict_id_of({t.kind, t.entity, t.base, values});
    for (std::size_t n = 4; n <= t.id.size(); ++n) {
      const auto it = options_.choices.find(t.id.substr(0, n));
      if (it == options_.choices.end()) continue;
      ++matches_[it->first];
      if (!t.choice) {
        t.choice = it->second;
        t.chosen_as = it->first;
      }
    }
    if (!t.choice && options_.prefer) t.choice = VoteChoice{false, *options_.prefer};
    if (t.choice && !t.choice->base && t.choice->annotator >= sides_.size() && !error_)
      error_ = Error(ErrorCode::invalid_argument, "conflict " + t.id.substr(0, 8) + ": there are only " +
                                                      std::to_string(sides_.size()) + " annotators");
    if (!t.choice) ++result_.unresolved;
    const auto c = t.choice;
    result_.ties.push_back(std::move(t));
    return c;
  }

  // MRG-60: per supervertex, the region most annotators gave it; ties grouped by their values.
  void vote_supervertices(DocumentParts& parts) {
    const std::size_t n = sides_[0]->supervertex_count(), k = sides_.size();
    std::map<std::vector<RegionId>, std::vector<std::uint32_t>> ties;
    std::vector<RegionId> votes(k);
    for (std::size_t s = 0; s < n; ++s) {
      for (std::size_t i = 0; i < k; ++i) votes[i] = sides_[i]->region_of_supervertex()[s];
      const auto winner = plurality(votes);
      if (winner) {
        parts.region_of_supervertex[s] = *winner;
      } else {
        ties[votes].push_back(static_cast<std::uint32_t>(s));
      }
    }
    for (auto& [values, svs] : ties) {
      VoteTie t;
      t.kind = "supervertex";
      t.entity = std::to_string(svs.size()) + " supervertices";
      t.base = region_text(b_.region_of_supervertex()[svs.front()]);
      for (const RegionId r : values) t.values.push_back(region_text(r));
      t.elements = svs;
      const auto c = decide(std::move(t)).value_or(VoteChoice{});
      for (const std::uint32_t s : svs)
        parts.region_of_supervertex[s] = c.base ? b_.region_of_supervertex()[s] : values[c.annotator];
    }
  }

  // MRG-61: each region of the vote takes the annotation most of the annotators that hold it gave
  // it (labels compared by name); a region none holds (the base's, chosen in a tie) keeps the base's.
  void vote_regions(DocumentParts& parts) {
    std::set<RegionId> used(parts.region_of_supervertex.begin(), parts.region_of_supervertex.end());
    parts.regions.clear();
    for (const RegionId r : used) {
      std::vector<std::pair<std::string, std::string>> votes;  // (label name, note) per holder
      std::vector<std::size_t> holders;
      for (std::size_t i = 0; i < sides_.size(); ++i) {
        const auto* e = sides_[i]->region(r);
        if (!e) continue;
        const Label* l = sides_[i]->label(e->annotation.label);
        votes.emplace_back(l ? l->name : "", e->annotation.note);
        holders.push_back(i);
      }
      RegionAnnotation a;
      if (votes.empty()) {
        if (const auto* e = b_.region(r)) a = annotation_here(b_, e->annotation);
      } else {
        std::optional<std::pair<std::string, std::string>> winner = plurality(votes);
        if (!winner) {
          VoteTie t;
          t.kind = "region label";
          t.entity = region_text(r);
          const auto* e = b_.region(r);
          const Label* bl = e ? b_.label(e->annotation.label) : nullptr;
          t.base = e ? (bl ? "label " + bl->name : "unlabelled") : "absent";
          for (std::size_t i = 0; i < sides_.size(); ++i) {
            const auto pos = std::find(holders.begin(), holders.end(), i);
            t.values.push_back(pos == holders.end() ? "absent"
                                                     : votes[static_cast<std::size_t>(pos - holders.begin())].first.empty()
                                                           ? "unlabelled"
                                                           : "label " + votes[static_cast<std::size_t>(pos - holders.begin())].first);
          }
          const auto c = decide(std::move(t)).value_or(VoteChoice{false, holders.front()});
          if (c.base && e) {
            a = annotation_here(b_, e->annotation);
          } else {
            const std::size_t from = c.base ? holders.front() : c.annotator;
            const auto* chosen = sides_[from < sides_.size() ? from : 0]->region(r);
            a = chosen ? annotation_here(*sides_[from], chosen->annotation) : RegionAnnotation{};
          }
        } else {
          const std::size_t from = holders[static_cast<std::size_t>(std::find(votes.begin(), votes.end(), *winner) - votes.begin())];
          a = annotation_here(*sides_[from], sides_[from]->region(r)->annotation);
        }
      }
      parts.regions.push_back({r, a});
    }
  }

  // An annotation of `side` with its label mapped to the vote's label of that name.
  RegionAnnotation annotation_here(const Document& side, RegionAnnotation a) {
    const Label* l = side.label(a.label);
    if (!l) {
      a.label = LabelId::none;
      return a;
    }
    const auto it = label_by_name_.find(l->name);
    a.label = it == label_by_name_.end() ? LabelId::none : it->second;
    return a;
  }

  // MRG-64: per region, how many annotators agree with it: they hold it under the same label
  // name and give it at least half of its supervertices.
  void record_agreement(DocumentParts& parts) {
    std::map<RegionId, std::vector<std::uint32_t>> members;
    for (std::size_t s = 0; s < parts.region_of_supervertex.size(); ++s)
      members[parts.region_of_supervertex[s]].push_back(static_cast<std::uint32_t>(s));
    std::map<LabelId, std::string> name_of;
    for (const auto& l : parts.labels) name_of[l.id] = l.name;
    for (const auto& r : parts.regions) {
      const auto& svs = members[r.id];
      const std::string label = name_of.contains(r.annotation.label) ? name_of[r.annotation.label] : "";
      std::size_t agreed = 0;
      for (const Document* d : sides_) {
        const auto* e = d->region(r.id);
        if (!e) continue;
        const Label* l = d->label(e->annotation.label);
        if ((l ? l->name : "") != label) continue;
        std::size_t same = 0;
        for (const std::uint32_t s : svs) same += d->region_of_supervertex()[s] == r.id;
        agreed += 2 * same >= svs.size();
      }
      result_.agreement.push_back({r.id, agreed, svs.size()});
      parts.metadata[agreement_key(r.id)] = std::to_string(agreed) + "/" + std::to_string(sides_.size());
    }
    // Keys of regions no longer there (an earlier vote's) go: the record is of this vote.
    std::set<std::string> current;
    for (const auto& r : parts.regions) current.insert(agreement_key(r.id));
    std::erase_if(parts.metadata,
                  [&](const auto& kv) { return kv.first.starts_with("agreement ") && !current.contains(kv.first); });
    std::sort(result_.agreement.begin(), result_.agreement.end(),
              [](const RegionAgreement& a, const RegionAgreement& b) { return raw(a.region) < raw(b.region); });
  }

  const Document& b_;
  std::span<const Document* const> sides_;
  const VoteOptions& options_;
  VoteResult result_;
  std::map<std::string, LabelId> label_by_name_;
  std::map<std::string, std::size_t> matches_;
  std::optional<Error> error_;
  const Document* unvoted_from_[3] = {nullptr, nullptr, nullptr};  // frames, masks, metadata
};

}  // namespace

std::string vote_choice_name(const VoteChoice& choice) {
  return choice.base ? "base" : "annotator " + std::to_string(choice.annotator + 1);
}

std::string agreement_key(model::RegionId region) { return "agreement " + model::id_to_hex(raw(region)); }

Result<VoteResult> vote(const model::Document& base, std::span<const model::Document* const> annotators,
                        const VoteOptions& options) {
  if (annotators.size() < 2) return Error(ErrorCode::invalid_argument, "a vote needs two or more annotators");
  const auto seg = [](const Document& d) { return d.is_segmented() ? d.segmentation()->content_hash() : 0; };
  for (const Document* d : annotators) {
    if (d->mesh().content_hash() != base.mesh().content_hash())
      return Error(ErrorCode::invalid_argument, "the documents are not over the same mesh: they cannot be merged");
    if (!d->is_segmented() || seg(*d) != seg(*annotators[0]) || seg(base) != seg(*d))
      return Error(ErrorCode::invalid_argument,
                   "a vote needs every document over the base's segmentation (an annotator re-segmented): merge three-way",
                   "MRG-60");
  }
  return Voter(base, annotators, options).run();
}

Result<HistoryVote> vote_histories(const History& base, std::span<const History* const> annotators,
                                   const VoteOptions& options, const ChangeMeta& meta, const ChoiceAuthors& authors) {
  std::vector<const model::Document*> states;
  for (const History* h : annotators) states.push_back(&h->current());
  auto voted = vote(base.current(), states, options);
  if (!voted) return voted.error();
  HistoryVote out;
  out.vote = std::move(*voted);
  if (!out.vote.merged) return out;
  History history = *annotators[0];
  Change change;
  change.id = UuidGenerator::random().next();
  change.parent = history.head();
  change.author = meta.author;
  change.time_ms = meta.time_ms;
  change.title = meta.title;
  change.merge_parent = annotators[1]->head();
  // Every other annotator's changes since the base, each once (copies share their prefix).
  std::set<Uuid> held;
  for (const Change& c : history.changes()) held.insert(c.id);
  for (std::size_t k = 1; k < annotators.size(); ++k) {
    const std::size_t from = shared_changes(base, *annotators[k]).value_or(0);
    for (std::size_t i = from; i < annotators[k]->changes().size(); ++i)
      if (held.insert(annotators[k]->changes()[i].id).second) change.merged.push_back(annotators[k]->changes()[i]);
  }
  for (const VoteTie& t : out.vote.ties) {
    if (!t.choice) continue;
    Resolution r{t.id, t.kind, t.entity, vote_choice_name(*t.choice), t.chosen_as.empty(), meta.author, meta.time_ms};
    if (const auto it = authors.find(t.chosen_as); !t.chosen_as.empty() && it != authors.end()) {
      r.author = it->second.author;
      r.time_ms = it->second.time_ms;
    }
    change.resolutions.push_back(std::move(r));
  }
  if (Status recorded = commit_transition(history, std::move(change), *out.vote.merged, "recording the vote"); !recorded)
    return recorded.error();
  out.history = std::move(history);
  return out;
}

}  // namespace sm::ops
