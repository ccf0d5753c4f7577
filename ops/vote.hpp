#pragma once
// Merging several annotators' work by vote (spec/merge.md MRG-60 … MRG-66): each supervertex takes
// the region that most annotators gave it, each region the label most of those who kept it gave
// it; ties are conflicts, resolved per conflict by naming an annotator (or the base). The result
// records per region how many annotators agreed with it — the consensus dataset papers report.

#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ops/merge_history.hpp"

namespace sm::ops {

// A tie's resolution: the value of annotator `annotator` (0-based), or the base's.
struct VoteChoice {
  bool base = false;
  std::size_t annotator = 0;
  bool operator==(const VoteChoice&) const = default;
};
// "base" or "annotator N" (N 1-based): the text a resolution records (HIST-41).
std::string vote_choice_name(const VoteChoice& choice);

struct VoteTie {
  std::string id;      // 16 hex digits from the tie's kind, entity and values (MRG-50)
  std::string kind;    // "supervertex" or "region label"
  std::string entity;  // "12 supervertices", "region 0123…"
  std::string base;
  std::vector<std::string> values;      // one per annotator
  std::vector<std::uint32_t> elements;  // supervertex ties: every supervertex with these values
  std::optional<VoteChoice> choice;
  std::string chosen_as;  // the key of VoteOptions::choices that chose it
};

struct RegionAgreement {
  model::RegionId region = model::RegionId::none;
  std::size_t agreed = 0;  // annotators with the region, its label, and most of its supervertices
  std::size_t supervertices = 0;
};

struct VoteOptions {
  std::map<std::string, VoteChoice> choices;  // by tie id or a unique prefix (≥ 4 digits)
  std::optional<std::size_t> prefer;          // every tie not chosen: this annotator's value
};

struct VoteResult {
  std::optional<model::Document> merged;  // unless ties remain unresolved
  std::vector<VoteTie> ties;
  std::size_t unresolved = 0;
  std::vector<std::string> unmatched_choices;
  std::vector<RegionAgreement> agreement;  // per region of the merged document, ascending id
  std::size_t annotators = 0;
};

// `annotators` (two or more) and `base` over one mesh and one segmentation. Frames, masks and
// metadata are not voted on: at most one annotator may have changed each (else an error).
Result<VoteResult> vote(const model::Document& base, std::span<const model::Document* const> annotators,
                        const VoteOptions& options = {});

// The metadata key that records a region's agreement ("agreement 0123…" = "3/5"), MRG-64.
std::string agreement_key(model::RegionId region);

struct HistoryVote {
  VoteResult vote;
  std::optional<History> history;  // the first annotator's plus one merge change
};

// The vote recorded as a merge change on the first annotator's history (MRG-65): its `merged`
// holds every other annotator's changes since the base, its resolutions every tie's choice.
Result<HistoryVote> vote_histories(const History& base, std::span<const History* const> annotators,
                                   const VoteOptions& options, const ChangeMeta& meta, const ChoiceAuthors& authors = {});

}  // namespace sm::ops
