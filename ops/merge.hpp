#pragma once
// Three-way merge of annotation documents (spec/merge.md): every entity — a supervertex's
// region, a region's annotation, a label's name, colour and classes, a frame, a mask tile, a
// metadata key — takes the side that changed it; both sides changing it differently is a
// conflict, reported as data. The merge identities hold by construction:
// merge3(b, x, x) = x, merge3(b, b, y) = y, merge3(b, x, b) = x.

#include <optional>
#include <string>
#include <vector>

#include "model/document.hpp"

namespace sm::ops {

enum class Side { ours, theirs };

struct Conflict {
  // "segmentation", "supervertex", "region", "label name", "label colour", "label classes",
  // "label", "frame", "mask", "mask tile", "metadata".
  std::string kind;
  std::string entity;                   // "region 0123…", "supervertex 17", "frame …/tile 3", "key scene"
  std::string base, ours, theirs;       // the three values, readable ("absent" when missing)
  std::vector<std::uint32_t> elements;  // supervertex conflicts: every supervertex with these values
};

struct MergeOptions {
  std::optional<Side> prefer;  // resolves every conflict towards this side
};

struct MergeResult {
  std::optional<model::Document> merged;  // set unless conflicts remain unresolved
  std::vector<Conflict> conflicts;        // every conflict found (resolved ones too, with prefer)
  bool resolved = false;                  // conflicts were resolved by `prefer`
  // What came from each side (entities whose merged value is that side's change).
  std::size_t from_ours = 0, from_theirs = 0;
};

// All three over one mesh (else an error). Region, label and frame ids are global (derived from
// change ids), so the same id on two sides is the same entity.
Result<MergeResult> merge3(const model::Document& base, const model::Document& ours, const model::Document& theirs,
                           const MergeOptions& options = {});

}  // namespace sm::ops
