#pragma once
// A semantic diff of two annotation documents over one mesh (spec/merge.md MRG-1 … MRG-5):
// regions added, removed and relabelled, supervertices (or vertices) moved between regions per
// region pair, labels, frames, mask tiles and metadata changed. With shared history, entities
// match by id and the changes since the common ancestor are listed; without, regions match by
// vertex overlap (greedy on the symmetric-difference cost, as ScanNet's annotation tools compare
// annotators) and labels by name.

#include <optional>
#include <string>
#include <vector>

#include "ops/history.hpp"
#include "ops/summary.hpp"

namespace sm::ops {

struct RegionMove {
  RegionId from = RegionId::none;  // in A
  RegionId to = RegionId::none;    // in B
  std::vector<std::uint32_t> supervertices;  // moved (same segmentation); empty otherwise
  std::uint64_t vertices = 0;
};
struct Relabel {
  RegionId a = RegionId::none, b = RegionId::none;
  std::string label_a, label_b;  // names, "" when unlabelled
  std::string note_a, note_b;
};
struct LabelChange {
  std::string name_a, name_b;  // "" when absent on that side
  std::string what;            // "added", "removed", "renamed", "recoloured", "classes"
};

struct DocumentDiff {
  bool shared_history = false;
  std::size_t shared_changes = 0;
  std::vector<ChangeSummary> only_a, only_b;  // changes since the common ancestor
  bool same_segmentation = true;
  std::vector<RegionId> added;    // in B, matched to nothing in A
  std::vector<RegionId> removed;  // in A, matched to nothing in B
  std::vector<std::pair<RegionId, RegionId>> matched;  // (A, B) when matched by overlap
  std::vector<Relabel> relabelled;
  std::vector<RegionMove> moved;
  std::vector<LabelChange> labels;
  std::vector<std::string> frames_added, frames_removed;  // frame ids (hex)
  std::vector<std::pair<std::string, std::size_t>> mask_tiles_changed;  // frame id (hex), tiles
  std::vector<std::string> metadata_changed;                            // keys
  bool empty() const;
};

// `a` and `b` over one mesh (else an error).
Result<DocumentDiff> diff(const History& a, const History& b);

}  // namespace sm::ops
