#pragma once
// What reading a document keeps besides the History it decodes to: the file image it was read
// from and which decoded objects its big sections hold. Saving the document again writes those
// sections' stored bytes as they are instead of encoding and compressing 4–60 MB anew (FMT-22,
// FMT-23), and a mesh whose decoding was deferred (FMT-81) decodes from them when first used.
// It belongs to whoever read the document (a DocumentStore holds it beside its History), so
// nothing of a document outlives it in the process (FMT-80).

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "format/container.hpp"
#include "model/mesh.hpp"
#include "model/segmentation.hpp"

namespace sm::format {

// A whole file as read, in huge-page memory whose pages only the read touches.
using FileImage = std::vector<std::byte, UninitializedAllocator<std::byte>>;

struct StoredSections {
  std::shared_ptr<const FileImage> image;  // null: nothing stored (a document made in memory)
  // The mesh section's stored bytes (a span of *image) and the very mesh they decode to.
  std::shared_ptr<const model::Mesh> mesh;
  std::span<const std::byte> mesh_bytes;
  // The segmentations section's stored bytes and the list of segmentations they decode to.
  std::vector<std::shared_ptr<const model::Segmentation>> segmentations;
  std::span<const std::byte> segmentation_bytes;

  // The stored bytes of `m`'s section when `m` is the mesh they were read as; else empty.
  std::span<const std::byte> mesh_section_of(const model::Mesh& m) const;
  // The stored bytes of the segmentations section when `items` are exactly the segmentations it
  // decoded to (the very objects), in that order: every save after an edit but a new
  // segmentation, so a CLI verb's fold (CLI-20) re-encodes only the small sections.
  std::span<const std::byte> segmentations_section_of(const std::vector<std::shared_ptr<const model::Segmentation>>& items) const;
};

}  // namespace sm::format
