#include "app/document_session.hpp"

#include <algorithm>

#include "app/change_meta.hpp"

namespace sm::app {

namespace {
std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}
}  // namespace

Status DocumentSession::adopt(Result<format::DocumentStore> store) {
  if (!store) return store.error();
  // Release the old lock before taking over: the old store's destructor closes it.
  store_.reset();
  store_.emplace(std::move(*store));
  return notify({});
}

Status DocumentSession::notify(Status status) {
  if (status && listener_) listener_();
  return status;
}

Status DocumentSession::open(const std::filesystem::path& path) {
  import_warnings_.clear();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return import_scannet(path, document_path_for(path));
  const std::string ext = lower_extension(path);
  if (ext == ".ply" || ext == ".obj") return import_mesh(path, document_path_for(path));
  if (!std::filesystem::exists(path)) return Error(ErrorCode::io, "no such file", path.string());
  if (store_ && std::filesystem::equivalent(store_->path(), path)) return {};  // already open
  return adopt(format::DocumentStore::open(path, format::OpenMode::write));
}

Status DocumentSession::create(const std::filesystem::path& document, Result<format::SceneImport> scene) {
  if (!scene) return scene.error();
  import_warnings_ = scene->warnings;
  return adopt(format::create_document(document, *scene, change_meta("")));
}

Status DocumentSession::import_mesh(const std::filesystem::path& mesh, const std::filesystem::path& document) {
  return create(document, format::read_mesh_import(mesh));
}

Status DocumentSession::import_scannet(const std::filesystem::path& folder, const std::filesystem::path& document) {
  // Label classes from the built-in ScanNet table; a label it lacks is a warning (IO-6).
  return create(document, format::read_scannet_import(folder, {}));
}

std::filesystem::path DocumentSession::document_path_for(const std::filesystem::path& source) {
  std::filesystem::path bare = source.lexically_normal();
  if (!bare.has_filename()) bare = bare.parent_path();  // "scan/" names the folder "scan"
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(source, ec);
  const std::string stem = folder ? bare.filename().string() : bare.stem().string();
  std::filesystem::path candidate = bare.parent_path() / (stem + ".smk");
  for (int n = 2; std::filesystem::exists(candidate); ++n)
    candidate = bare.parent_path() / (stem + "-" + std::to_string(n) + ".smk");
  return candidate;
}

Status DocumentSession::save() {
  if (!store_) return Error(ErrorCode::precondition, "no document is open");
  return notify(store_->save());
}

Status DocumentSession::save_as(const std::filesystem::path& path) {
  if (!store_) return Error(ErrorCode::precondition, "no document is open");
  if (std::filesystem::exists(path) && std::filesystem::equivalent(path, store_->path())) return save();
  // The new file gets the whole history; the old file keeps what it had (and its journal).
  return adopt(format::DocumentStore::create(path, store_->history(), /*overwrite=*/true));
}

void DocumentSession::close() {
  store_.reset();
  if (listener_) listener_();
}

Status DocumentSession::edit(const std::string& title, const std::function<Status(ops::ChangeBuilder&)>& edit) {
  if (!store_) return Error(ErrorCode::precondition, "no document is open");
  bool unchanged = false;
  auto done = store_->edit(change_meta(title), [&](ops::ChangeBuilder& b) -> Status {
    SM_TRY(edit(b));
    unchanged = b.empty();
    if (unchanged) return Error(ErrorCode::precondition, "nothing changed");  // no empty change in the history
    return {};
  });
  if (!done) return done.error();
  return notify({});
}

Result<format::CommandOutcome> DocumentSession::run(const ops::EditCommand& command) {
  if (!store_) return Error(ErrorCode::precondition, "no document is open");
  auto done = format::run_command(*store_, change_meta(command.title), command);
  if (!done) return done.error();
  if (!done->change) return Error(ErrorCode::precondition, "nothing changed");
  SM_TRY(notify({}));
  return done;
}

Status DocumentSession::commit(ops::Change change) {
  if (!store_) return Error(ErrorCode::precondition, "no document is open");
  auto done = store_->commit(std::move(change));
  if (!done) return done.error();
  return notify({});
}

Status DocumentSession::undo() {
  if (!store_) return Error(ErrorCode::precondition, "no document is open");
  auto done = store_->undo(change_meta(""));
  if (!done) return done.error();
  return notify({});
}

Status DocumentSession::redo() {
  if (!store_) return Error(ErrorCode::precondition, "no document is open");
  auto done = store_->redo(change_meta(""));
  if (!done) return done.error();
  return notify({});
}

}  // namespace sm::app

namespace sm::app {

Result<std::size_t> DocumentSession::go_to(std::size_t point) {
  if (!store_) return Error(ErrorCode::precondition, "no document is open");
  auto steps = store_->go_to(point, change_meta(""));
  // Steps taken before a failure are real changes: the views must show them either way.
  if (listener_) listener_();
  return steps;
}

}  // namespace sm::app
