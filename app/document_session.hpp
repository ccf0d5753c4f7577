#pragma once
// The document the app edits: a format::DocumentStore (file + journal + lock), or nothing yet.
// Every change goes through here, so each is journaled the moment it is made and every view
// hears about it once. No wxWidgets here: this is the app's model side.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "format/command_run.hpp"
#include "format/document_store.hpp"
#include "format/scene_import.hpp"

namespace sm::app {

class DocumentSession {
 public:
  // Called after every successful open, edit, undo, redo or save.
  using Listener = std::function<void()>;
  void set_listener(Listener listener) { listener_ = std::move(listener); }

  bool is_open() const { return store_.has_value(); }
  const format::DocumentStore& store() const { return *store_; }
  const model::Document& document() const { return store_->history().current(); }
  const ops::History& history() const { return store_->history(); }
  const std::filesystem::path& path() const { return store_->path(); }
  std::filesystem::path folder() const { return store_->path().parent_path(); }
  // Unsaved changes live in the journal (durable, but not yet folded into the file).
  bool dirty() const { return store_ && store_->journaled_changes() > 0; }

  // Opens a .smk (replaying its journal), or imports a .ply/.obj mesh or a ScanNet scan folder
  // into a new .smk beside it.
  Status open(const std::filesystem::path& path);
  // A store opened elsewhere (app/document_preload.hpp) becomes the session's document.
  Status open_store(Result<format::DocumentStore> store) {
    import_warnings_.clear();
    return adopt(std::move(store));
  }
  // The same code path as `scenemark import MESH` / `import scannet` (format/scene_import.hpp).
  Status import_mesh(const std::filesystem::path& mesh, const std::filesystem::path& document);
  Status import_scannet(const std::filesystem::path& folder, const std::filesystem::path& document);
  // What the last import warned about (each names the file and the entry).
  const std::vector<std::string>& import_warnings() const { return import_warnings_; }
  Status save();
  Status save_as(const std::filesystem::path& path);
  void close();

  // One command = one change (REF-*): `edit` adds its ops to the builder. An edit that adds
  // nothing records nothing and is reported as a precondition error ("nothing changed").
  Status edit(const std::string& title, const std::function<Status(ops::ChangeBuilder&)>& edit);
  // An ops command (ops/refine_commands.hpp, ops/stroke_command.hpp) as one change, recorded as
  // the CLI records it (format::run_command: same title, same ops). A command that changes
  // nothing records nothing and is a precondition error ("nothing changed"), as `edit`.
  Result<format::CommandOutcome> run(const ops::EditCommand& command);
  // A change computed elsewhere (a background command on a copy of the document).
  Status commit(ops::Change change);
  Status undo();
  Status redo();
  // Undo or redo step by step to a point of the history (ops::History::go_to), each step
  // journaled; listeners hear once, at the end. Returns the number of steps.
  Result<std::size_t> go_to(std::size_t point);

  // Where importing `source` puts its document: MESH.smk for a mesh, FOLDER.smk beside a scan
  // folder, or NAME-2.smk … when that is taken.
  static std::filesystem::path document_path_for(const std::filesystem::path& source);

 private:
  Status adopt(Result<format::DocumentStore> store);
  Status notify(Status status);
  Status create(const std::filesystem::path& document, Result<format::SceneImport> scene);

  std::optional<format::DocumentStore> store_;
  Listener listener_;
  std::vector<std::string> import_warnings_;
};

}  // namespace sm::app
