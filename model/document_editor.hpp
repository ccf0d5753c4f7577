#pragma once
// The primitive mutations of a Document. Only ops/ uses this header: every other change to a
// document goes through an op, so that it is validated, recorded and undoable. The primitives
// assume their op validated the preconditions; they assert rather than check.

#include <optional>

#include "model/document.hpp"

namespace sm::model {

class DocumentEditor {
 public:
  explicit DocumentEditor(Document& doc) : doc_(doc) {}

  void set_segmentation(std::shared_ptr<const Segmentation> segmentation, std::vector<RegionId> region_of_sv,
                        const std::vector<RegionRecord>& regions);
  void move_supervertex(SupervertexIndex s, RegionId to);
  void insert_region(const RegionRecord& record);
  void erase_region(RegionId id);
  void set_region_annotation(RegionId id, RegionAnnotation annotation);
  void put_label(const Label& label);  // insert or replace
  void erase_label(LabelId id);
  void insert_frame(std::size_t position, const Frame& frame);
  void erase_frame(std::size_t position);
  void set_mask(FrameId frame, const std::optional<Mask>& mask);
  void set_mask_tile(FrameId frame, std::size_t tile, Mask::TilePtr value);
  void set_metadata(const std::string& key, const std::optional<std::string>& value);

 private:
  Document& doc_;
};

}  // namespace sm::model
