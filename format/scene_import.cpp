#include "format/scene_import.hpp"

#include "format/mesh_io.hpp"

namespace sm::format {

namespace {
// The folder's own name, also when it was given with a trailing slash.
std::string folder_name(const std::filesystem::path& folder) {
  const auto normal = folder.lexically_normal();
  return (normal.has_filename() ? normal : normal.parent_path()).filename().string();
}
}  // namespace

Result<SceneImport> read_mesh_import(const std::filesystem::path& path) {
  auto data = read_mesh(path);
  if (!data) return data.error();
  auto mesh = model::Mesh::create(std::move(*data));
  if (!mesh) return mesh.error().within(path.string());
  SceneImport scene;
  scene.mesh = *mesh;
  const std::string source = path.filename().string();
  scene.title = "Import " + source;
  scene.summary = std::to_string(scene.mesh->vertex_count()) + " vertices, " + std::to_string(scene.mesh->face_count()) + " faces";
  scene.first_change = [source](ops::ChangeBuilder& b) { return b.set_metadata("source", source); };
  return scene;
}

Result<SceneImport> read_scannet_import(const std::filesystem::path& folder, const ScannetImportOptions& options) {
  auto read = read_scannet_scene(folder, options);
  if (!read) return read.error();
  SceneImport scene;
  scene.mesh = read->mesh;
  scene.title = "Import ScanNet " + folder_name(folder);
  scene.summary = std::to_string(read->mesh->vertex_count()) + " vertices, " +
                  std::to_string(read->annotation.source_ids.size()) + " segments, " +
                  std::to_string(read->annotation.labels.size()) + " labels";
  scene.warnings = std::move(read->warnings);
  // std::function needs a copyable callable; the annotation (arrays the size of the mesh) is
  // shared, and moved into the change the one time it is recorded.
  auto annotation = std::make_shared<ImportedAnnotation>(std::move(read->annotation));
  scene.first_change = [annotation](ops::ChangeBuilder& b) { return record_annotation(b, std::move(*annotation)); };
  return scene;
}

Result<DocumentStore> create_document(const std::filesystem::path& path, std::shared_ptr<const model::Mesh> mesh,
                                      const ops::ChangeMeta& meta,
                                      const std::function<Status(ops::ChangeBuilder&)>& first_change, bool overwrite) {
  ops::History history{model::Document(std::move(mesh))};
  auto recorded = history.edit(meta, first_change);
  if (!recorded) return recorded.error();
  return DocumentStore::create(path, std::move(history), overwrite);
}

Result<DocumentStore> create_document(const std::filesystem::path& path, const SceneImport& scene, ops::ChangeMeta meta,
                                      bool overwrite) {
  meta.title = scene.title;
  return create_document(path, scene.mesh, meta, scene.first_change, overwrite);
}

}  // namespace sm::format
