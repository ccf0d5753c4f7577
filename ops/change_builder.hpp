#pragma once
// Builds a Change against a live document: every op's before-state is read from the document
// as it stands after the ops already added, so callers cannot record it wrong. Ops are applied
// as they are added; a builder destroyed without finish() reverts them.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ops/change.hpp"

namespace sm::ops {

class ChangeBuilder {
 public:
  // `change_id` is the id the finished change will carry; new entity ids derive from it.
  ChangeBuilder(model::Document& doc, Uuid change_id);
  ~ChangeBuilder();
  ChangeBuilder(const ChangeBuilder&) = delete;
  ChangeBuilder& operator=(const ChangeBuilder&) = delete;

  const model::Document& document() const { return doc_; }
  const Uuid& change_id() const { return change_id_; }
  bool empty() const { return ops_.empty(); }

  // OP-30: a command names its change once it knows what it touched ("Merge 2 regions", not the
  // "Merge regions" it could say before resolving the stroke). History::edit records this title
  // instead of the one it was given, checked by CHG-5 like any other.
  void name(std::string title) { title_ = std::move(title); }
  const std::optional<std::string>& title() const { return title_; }

  // Adds a fully formed op (validated, then applied).
  Status add(Op op);

  // Hierarchy. `region_of_supervertex` indexes into `regions`, which get fresh ids.
  Status replace_segmentation(std::shared_ptr<const model::Segmentation> segmentation,
                              std::span<const std::uint32_t> region_of_supervertex,
                              std::span<const model::RegionAnnotation> regions);
  Result<RegionId> create_region(model::RegionAnnotation annotation = {});
  Status delete_region(RegionId region);
  Status assign(std::span<const SupervertexIndex> supervertices, RegionId to);
  // Moves every supervertex of `sources` into `target` and deletes the emptied sources.
  Status merge_regions(RegionId target, std::span<const RegionId> sources);
  // Moves `supervertices` into a new region (with the annotation of the region they leave
  // when they all leave one) and deletes any region this empties.
  Result<RegionId> extract(std::span<const SupervertexIndex> supervertices);
  Status set_region_label(RegionId region, LabelId label);
  Status set_region_note(RegionId region, std::string note);

  // Labels.
  Result<LabelId> create_label(std::string name, model::Rgb8 color, std::optional<int> nyu40 = {},
                               std::optional<int> scannet = {});
  Status delete_label(LabelId label);
  Status rename_label(LabelId label, std::string name);
  Status recolor_label(LabelId label, model::Rgb8 color);
  Status set_label_classes(LabelId label, std::optional<int> nyu40, std::optional<int> scannet);

  // Frames and masks. `frame.id` is ignored: the frame gets a fresh id.
  Result<FrameId> add_frame(model::Frame frame, std::optional<std::size_t> position = {});
  Status remove_frame(FrameId frame);  // its mask goes with it
  Status set_mask(FrameId frame, std::optional<model::Mask> mask);
  // Sets pixel (x, y) to value for each (x, y, value); touches only the tiles involved.
  struct Pixel {
    std::uint32_t x, y;
    RegionId value;
  };
  Status paint_mask(FrameId frame, std::span<const Pixel> pixels);

  Status set_metadata(std::string key, std::optional<std::string> value);

  // The ops added, leaving the document changed.
  std::vector<Op> finish();
  // Reverts every op added and forgets them.
  void rollback();

 private:
  std::uint64_t mint();

  model::Document& doc_;
  Uuid change_id_;
  std::uint32_t next_ordinal_ = 0;
  std::vector<Op> ops_;
  bool finished_ = false;
  std::optional<std::string> title_;
};

}  // namespace sm::ops
