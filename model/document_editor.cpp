#include "model/document_editor.hpp"

#include <string>

namespace sm::model {

void DocumentEditor::set_segmentation(std::shared_ptr<const Segmentation> segmentation, std::vector<RegionId> region_of_sv,
                                      const std::vector<RegionRecord>& regions) {
  doc_.segmentation_ = std::move(segmentation);
  doc_.region_of_sv_ = std::move(region_of_sv);
  doc_.regions_.clear();
  for (const auto& r : regions) doc_.regions_.emplace(r.id, RegionEntry{r.annotation, {}, 0});
  doc_.rebuild_region_index();
}

void DocumentEditor::move_supervertex(SupervertexIndex s, RegionId to) {
  const RegionId from = doc_.region_of_sv_[s];
  if (from == to) return;
  auto& source = doc_.regions_.at(from);
  auto& target = doc_.regions_.at(to);
  const std::uint32_t size = doc_.segmentation_->size_of(s);
  // Swap-remove from the source list, fixing the slot of the supervertex moved into the hole.
  const std::uint32_t slot = doc_.slot_of_sv_[s];
  const SupervertexIndex last = source.supervertices.back();
  source.supervertices[slot] = last;
  doc_.slot_of_sv_[last] = slot;
  source.supervertices.pop_back();
  source.vertex_count -= size;
  doc_.slot_of_sv_[s] = static_cast<std::uint32_t>(target.supervertices.size());
  target.supervertices.push_back(s);
  target.vertex_count += size;
  doc_.region_of_sv_[s] = to;
}

void DocumentEditor::insert_region(const RegionRecord& record) {
  const bool inserted = doc_.regions_.emplace(record.id, RegionEntry{record.annotation, {}, 0}).second;
  SM_ASSERT(inserted, "region " + id_to_hex(raw(record.id)) + " already exists");
}

void DocumentEditor::erase_region(RegionId id) {
  auto it = doc_.regions_.find(id);
  SM_ASSERT(it != doc_.regions_.end() && it->second.supervertices.empty(),
            "erasing region " + id_to_hex(raw(id)) + " that is absent or not empty");
  doc_.regions_.erase(it);
}

void DocumentEditor::set_region_annotation(RegionId id, RegionAnnotation annotation) {
  doc_.regions_.at(id).annotation = std::move(annotation);
}

void DocumentEditor::put_label(const Label& label) { doc_.labels_[label.id] = label; }

void DocumentEditor::erase_label(LabelId id) { doc_.labels_.erase(id); }

void DocumentEditor::insert_frame(std::size_t position, const Frame& frame) {
  SM_ASSERT(position <= doc_.frames_.size(), "frame position " + std::to_string(position));
  doc_.frames_.insert(doc_.frames_.begin() + static_cast<std::ptrdiff_t>(position), frame);
  // Appending (adding frames, redoing) keeps every other position; an insert inside shifts them.
  if (position + 1 == doc_.frames_.size()) doc_.frame_position_.insert_or_assign(frame.id, position);
  else doc_.rebuild_frame_index();
}

void DocumentEditor::erase_frame(std::size_t position) {
  SM_ASSERT(position < doc_.frames_.size(), "frame position " + std::to_string(position));
  const FrameId id = doc_.frames_[position].id;
  doc_.frames_.erase(doc_.frames_.begin() + static_cast<std::ptrdiff_t>(position));
  if (position == doc_.frames_.size()) doc_.frame_position_.erase(id);
  else doc_.rebuild_frame_index();
}

void DocumentEditor::set_mask(FrameId frame, const std::optional<Mask>& mask) {
  if (mask)
    doc_.masks_.insert_or_assign(frame, *mask);
  else
    doc_.masks_.erase(frame);
}

void DocumentEditor::set_mask_tile(FrameId frame, std::size_t tile, Mask::TilePtr value) {
  doc_.masks_.at(frame).tiles_.at(tile) = std::move(value);
}

void DocumentEditor::set_metadata(const std::string& key, const std::optional<std::string>& value) {
  if (value)
    doc_.metadata_[key] = *value;
  else
    doc_.metadata_.erase(key);
}

}  // namespace sm::model
