#include "format/stored_sections.hpp"

namespace sm::format {

std::span<const std::byte> StoredSections::mesh_section_of(const model::Mesh& m) const {
  return mesh.get() == &m ? mesh_bytes : std::span<const std::byte>{};
}

std::span<const std::byte> StoredSections::segmentations_section_of(
    const std::vector<std::shared_ptr<const model::Segmentation>>& items) const {
  if (items.empty() || items.size() != segmentations.size()) return {};
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i] != segmentations[i]) return {};
  return segmentation_bytes;
}

}  // namespace sm::format
