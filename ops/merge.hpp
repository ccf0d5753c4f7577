#pragma once
// Three-way merge of annotation documents (spec/merge.md): every entity — a supervertex's
// region, a region's annotation, a label's name, colour and classes, a frame, a mask tile, a
// metadata key — takes the side that changed it; both sides changing it differently is a
// conflict, reported as data. The merge identities hold by construction:
// merge3(b, x, x) = x, merge3(b, b, y) = y, merge3(b, x, b) = x.
//
// Each conflict has an id derived from what it is about (MRG-50), so it can be resolved on its
// own: ours, theirs or base (MRG-51 … MRG-55).

#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/document.hpp"

namespace sm::ops {

enum class Side { ours, theirs };
// What one conflict takes: a side's value, or the base's (MRG-51).
enum class Choice { ours, theirs, base };
const char* choice_name(Choice choice);
std::optional<Choice> parse_choice(std::string_view text);
inline Choice choice_of(Side side) { return side == Side::ours ? Choice::ours : Choice::theirs; }

struct Conflict {
  std::string id;  // 16 hex digits from the conflict's kind, entity and values (MRG-50)
  // "segmentation", "supervertex", "region", "label name", "label colour", "label classes",
  // "label", "frame", "mask", "mask tile", "metadata".
  std::string kind;
  std::string entity;                   // "region 0123…", "supervertex 17", "frame …/tile 3", "key scene"
  std::string base, ours, theirs;       // the three values, readable ("absent" when missing)
  std::vector<std::uint32_t> elements;  // supervertex conflicts: every supervertex with these values
  std::optional<Choice> choice;         // how it was resolved; none: unresolved
  bool by_prefer = false;               // the choice came from `prefer`, not from a per-conflict choice
  std::string chosen_as;                // the key of MergeOptions::choices that chose it
  bool base_choosable = true;           // false where the base holds no value to take (MRG-52)
};

struct MergeOptions {
  std::optional<Side> prefer;  // resolves every conflict not chosen below towards this side
  // Per-conflict choices (MRG-51), keyed by conflict id or a unique prefix of at least 4 digits.
  std::map<std::string, Choice> choices = {};
};

struct MergeResult {
  std::optional<model::Document> merged;  // set unless conflicts remain unresolved
  std::vector<Conflict> conflicts;        // every conflict found (resolved ones too)
  bool resolved = false;                  // there were conflicts, and every one was resolved
  std::size_t unresolved = 0;
  // Choices whose name matched no conflict of this merge (MRG-53: the caller decides if that is
  // an error; a choice can make a reference conflict of MRG-18 disappear).
  std::vector<std::string> unmatched_choices;
  // What came from each side (entities whose merged value is that side's change).
  std::size_t from_ours = 0, from_theirs = 0;
};

// All three over one mesh (else an error). Region, label and frame ids are global (derived from
// change ids), so the same id on two sides is the same entity. A choice naming two conflicts, or
// `base` for a conflict whose base holds nothing, is an error.
Result<MergeResult> merge3(const model::Document& base, const model::Document& ours, const model::Document& theirs,
                           const MergeOptions& options = {});

// A conflict's id from the texts that say what it is about (MRG-50): 16 hex digits.
std::string conflict_id_of(std::initializer_list<std::string_view> parts);

// What may name a conflict (MRG-50): 4 to 16 lower-case hex digits, a prefix of an id.
bool is_conflict_name(std::string_view text);

// The shortest prefix (at least 8 digits) that tells the conflict's id from every other's.
std::string short_conflict_id(const std::vector<Conflict>& conflicts, const std::string& id);

}  // namespace sm::ops
