#pragma once
// A new document from outside data: the one code path of `scenemark import MESH`,
// `scenemark import scannet` and the app's File ▸ Open / Import, so that a document reads the
// same whoever made it — the mesh as the base and one first change (titled "Import room.ply",
// "Import ScanNet scene0000_00") that records what came with it.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "format/document_store.hpp"
#include "format/scannet_interop.hpp"

namespace sm::format {

// What was read, before anything is written.
struct SceneImport {
  std::shared_ptr<const model::Mesh> mesh;
  std::string title;                  // of the first change
  std::string summary;                // "81234 vertices, 120 segments, 18 labels": for progress lines
  std::vector<std::string> warnings;  // each names the file and the entry
  std::function<Status(ops::ChangeBuilder&)> first_change;
};

// A PLY or OBJ mesh; the first change records its file name as metadata "source".
Result<SceneImport> read_mesh_import(const std::filesystem::path& mesh);
// A ScanNet scan folder (format/scannet_interop.hpp): supervertices, regions and labels.
Result<SceneImport> read_scannet_import(const std::filesystem::path& folder, const ScannetImportOptions& options);

// A new document at `path` over `mesh`, with `first_change` recorded as its first change
// (`meta` says who, when and its title). Nothing is written when `first_change` fails.
Result<DocumentStore> create_document(const std::filesystem::path& path, std::shared_ptr<const model::Mesh> mesh,
                                      const ops::ChangeMeta& meta,
                                      const std::function<Status(ops::ChangeBuilder&)>& first_change,
                                      bool overwrite = false);
// The same for a scene that was read: `meta`'s title is the scene's.
Result<DocumentStore> create_document(const std::filesystem::path& path, const SceneImport& scene, ops::ChangeMeta meta,
                                      bool overwrite = false);

}  // namespace sm::format
