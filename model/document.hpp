#pragma once
// The annotation document as a value: mesh, hierarchy vertex → supervertex → region, labels,
// region annotations, frames and 2D masks. Copies share the immutable parts (mesh,
// segmentation, mask tiles). Only ops/ changes a document, through DocumentEditor.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "model/error.hpp"
#include "model/frame.hpp"
#include "model/ids.hpp"
#include "model/label.hpp"
#include "model/mask.hpp"
#include "model/mesh.hpp"
#include "model/region.hpp"
#include "model/segmentation.hpp"

namespace sm::model {

// A region with its members, as the document indexes it.
struct RegionEntry {
  RegionAnnotation annotation;
  std::vector<SupervertexIndex> supervertices;  // unordered
  std::uint64_t vertex_count = 0;
};

// Everything a document is made of, as a reader or importer hands it over.
struct DocumentParts {
  std::shared_ptr<const Mesh> mesh;
  std::shared_ptr<const Segmentation> segmentation;  // may be null: not segmented yet
  std::vector<RegionId> region_of_supervertex;       // one per supervertex
  std::vector<RegionRecord> regions;
  std::vector<Label> labels;
  std::vector<Frame> frames;
  std::vector<std::pair<FrameId, Mask>> masks;
  std::map<std::string, std::string> metadata;
};

class Document {
 public:
  // An unsegmented document over `mesh` (must not be null).
  explicit Document(std::shared_ptr<const Mesh> mesh);
  // Validates every invariant of `parts` (for files and importers): never trusts it.
  static Result<Document> assemble(DocumentParts parts);

  const Mesh& mesh() const { return *mesh_; }
  const std::shared_ptr<const Mesh>& mesh_ptr() const { return mesh_; }

  // Hierarchy. Without a segmentation there are no supervertices.
  bool is_segmented() const { return segmentation_ != nullptr; }
  const std::shared_ptr<const Segmentation>& segmentation() const { return segmentation_; }
  std::size_t supervertex_count() const { return region_of_sv_.size(); }
  RegionId region_of(SupervertexIndex s) const { return region_of_sv_[s]; }
  std::span<const RegionId> region_of_supervertex() const { return region_of_sv_; }
  RegionId region_of_vertex(VertexIndex v) const { return region_of_sv_[segmentation_->supervertex_of(v)]; }

  // Regions.
  std::size_t region_count() const { return regions_.size(); }
  const RegionEntry* region(RegionId id) const;
  bool has_region(RegionId id) const { return regions_.contains(id); }
  const std::unordered_map<RegionId, RegionEntry>& regions() const { return regions_; }
  std::vector<RegionId> region_ids_sorted() const;
  // The vertices of a region, ascending (costs the region's size).
  std::vector<VertexIndex> vertices_of(RegionId id) const;

  // Labels.
  const std::map<LabelId, Label>& labels() const { return labels_; }
  const Label* label(LabelId id) const;
  const Label* label_by_name(std::string_view name) const;

  // Frames, in capture order.
  const std::vector<Frame>& frames() const { return frames_; }
  std::optional<std::size_t> frame_position(FrameId id) const;
  const Frame* frame(FrameId id) const;

  // 2D masks, at most one per frame.
  const std::map<FrameId, Mask>& masks() const { return masks_; }
  const Mask* mask(FrameId id) const;

  const std::map<std::string, std::string>& metadata() const { return metadata_; }

  // Checks every INV-n of spec/model.md; the error names the rule and the entity.
  Status check_invariants() const;
  // xxHash over the canonical state (ids sorted, unordered sets in canonical order).
  std::uint64_t content_hash() const;
  // Bytes held by this document's own (unshared) state, excluding mesh and segmentation.
  std::size_t mutable_state_bytes() const;

  DocumentParts to_parts() const;

 private:
  friend class DocumentEditor;
  void rebuild_region_index();
  void rebuild_frame_index();

  std::shared_ptr<const Mesh> mesh_;
  std::shared_ptr<const Segmentation> segmentation_;
  std::vector<RegionId> region_of_sv_;
  std::vector<std::uint32_t> slot_of_sv_;  // position of each supervertex in its region's list
  std::unordered_map<RegionId, RegionEntry> regions_;
  std::map<LabelId, Label> labels_;
  std::vector<Frame> frames_;
  // Each frame's position in frames_, so that finding a frame by id (every AddFrame's check, every
  // mask) is O(1) and a million frames load and replay in linear time (INV-9).
  std::unordered_map<FrameId, std::size_t> frame_position_;
  std::map<FrameId, Mask> masks_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace sm::model
