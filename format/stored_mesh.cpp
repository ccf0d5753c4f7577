#include "format/stored_mesh.hpp"

#include <algorithm>
#include <mutex>

namespace sm::format {

namespace {

struct StoredMesh {
  const model::Mesh* key;
  std::weak_ptr<const model::Mesh> mesh;  // the entry is good only while this is the mesh at `key`
  std::shared_ptr<const std::vector<std::byte>> stored;
};

struct StoredMeshes {
  std::mutex mutex;
  std::vector<StoredMesh> entries;

  void prune() {
    std::erase_if(entries, [](const StoredMesh& e) { return e.mesh.expired(); });
  }
};

StoredMeshes& stored_meshes() {
  static StoredMeshes meshes;
  return meshes;
}

}  // namespace

void remember_stored_mesh(const std::shared_ptr<const model::Mesh>& mesh, std::span<const std::byte> stored) {
  if (!mesh || stored.empty()) return;
  auto bytes = std::make_shared<const std::vector<std::byte>>(stored.begin(), stored.end());
  auto& meshes = stored_meshes();
  std::lock_guard lock(meshes.mutex);
  meshes.prune();
  meshes.entries.push_back({mesh.get(), mesh, std::move(bytes)});
}

std::shared_ptr<const std::vector<std::byte>> stored_mesh_section(const model::Mesh& mesh) {
  auto& meshes = stored_meshes();
  std::lock_guard lock(meshes.mutex);
  meshes.prune();
  for (const auto& e : meshes.entries)
    if (e.key == &mesh && e.mesh.lock().get() == &mesh) return e.stored;
  return nullptr;
}

namespace {

struct StoredSegmentations {
  std::vector<const model::Segmentation*> keys;
  std::vector<std::weak_ptr<const model::Segmentation>> items;  // good while each is alive at its key
  std::shared_ptr<const std::vector<std::byte>> stored;
  bool alive() const {
    for (const auto& w : items)
      if (w.expired()) return false;
    return true;
  }
};

struct StoredSegmentationSections {
  std::mutex mutex;
  std::vector<StoredSegmentations> entries;
  void prune() {
    std::erase_if(entries, [](const StoredSegmentations& e) { return !e.alive(); });
  }
};

StoredSegmentationSections& stored_segmentation_sections() {
  static StoredSegmentationSections sections;
  return sections;
}

}  // namespace

void remember_stored_segmentations(const std::vector<std::shared_ptr<const model::Segmentation>>& items,
                                   std::span<const std::byte> stored) {
  if (items.empty() || stored.empty()) return;  // an empty table costs nothing to encode
  StoredSegmentations entry;
  for (const auto& s : items) {
    entry.keys.push_back(s.get());
    entry.items.push_back(s);
  }
  entry.stored = std::make_shared<const std::vector<std::byte>>(stored.begin(), stored.end());
  auto& sections = stored_segmentation_sections();
  std::lock_guard lock(sections.mutex);
  sections.prune();
  sections.entries.push_back(std::move(entry));
}

std::shared_ptr<const std::vector<std::byte>> stored_segmentations_section(
    const std::vector<std::shared_ptr<const model::Segmentation>>& items) {
  auto& sections = stored_segmentation_sections();
  std::lock_guard lock(sections.mutex);
  sections.prune();
  for (const auto& e : sections.entries) {
    if (e.keys.size() != items.size()) continue;
    bool same = true;
    for (std::size_t i = 0; same && i < items.size(); ++i) same = e.keys[i] == items[i].get() && e.items[i].lock() == items[i];
    if (same) return e.stored;
  }
  return nullptr;
}

}  // namespace sm::format
