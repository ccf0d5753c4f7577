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

}  // namespace sm::format
