#include "cli/cli_support.hpp"

#include <cstdio>

#include "cli/terminal_text.hpp"
#include "format/command_run.hpp"
#include "format/document_store.hpp"
#include "ops/author.hpp"
#include "format/scene_import.hpp"

namespace sm::cli {

int exit_code_for(const Error& error) { return int(ops::exit_code_for(error.code)); }

int report(const Error& error) {
  std::fprintf(stderr, "scenemark: error: %s\n", terminal_lines(error.what()).c_str());
  return exit_code_for(error);
}

ops::ChangeMeta change_meta(const GlobalOptions& options, std::string title, std::string gesture) {
  return format::change_meta(options.author, std::move(title), std::move(gesture));
}

Progress::Progress(const GlobalOptions& options, std::string what)
    : quiet_(options.quiet), what_(std::move(what)), start_(std::chrono::steady_clock::now()) {
  if (!quiet_) std::fprintf(stderr, "%s …\n", what_.c_str());
}

Progress::~Progress() {
  if (!finished_ && !quiet_) std::fprintf(stderr, "%s: stopped\n", what_.c_str());
}

void Progress::done(const std::string& detail) {
  finished_ = true;
  if (quiet_) return;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s: done in %.2f s%s%s\n", what_.c_str(), seconds, detail.empty() ? "" : ", ", detail.c_str());
}

void warn_about(const format::DocumentStore& store) {
  for (const auto& line : store.journal_report().notices()) std::fprintf(stderr, "scenemark: warning: %s\n", line.c_str());
}

Result<format::DocumentStore> open_document(const std::string& document, format::OpenMode mode,
                                            const format::ReadOptions& read) {
  auto store = format::DocumentStore::open(document, mode, read);
  if (store) warn_about(*store);
  return store;
}

Result<std::vector<format::DocumentStore>> open_documents(const std::vector<std::string>& documents) {
  std::vector<format::DocumentStore> stores;
  for (const auto& path : documents) {
    auto s = open_document(path, format::OpenMode::read);
    if (!s) return s.error();
    stores.push_back(std::move(*s));
  }
  return stores;
}

VerbResult finish_edit(format::DocumentStore& store, const std::optional<Error>& failure) {
  Status folded = format::finish_command(store);
  if (failure) {
    if (!folded) std::fprintf(stderr, "scenemark: error: %s\n", folded.error().what().c_str());
    return report(*failure);
  }
  return folded ? ok : report(folded.error());
}

VerbResult record_change(const std::string& document, const GlobalOptions& options, const ops::EditCommand& command,
                         const format::ReadOptions& read) {
  auto store = open_document(document, format::OpenMode::write, read);
  if (!store) return report(store.error());
  auto done = format::run_command(*store, change_meta(options, command.title), command);
  if (!done) return report(done.error());
  if (!done->change) {
    std::printf("%s: already so, nothing recorded\n", terminal_text(done->said).c_str());
    return ok;
  }
  std::printf("%s (change %zu: %zu ops)\n", terminal_text(done->said).c_str(), store->history().changes().size() - 1,
              done->change->ops.size());
  return finish_edit(*store);
}

VerbResult record_change(const std::string& document, const GlobalOptions& options, const std::string& title,
                         const std::function<Result<std::string>(ops::ChangeBuilder&)>& edit,
                         const format::ReadOptions& read) {
  return record_change(document, options, ops::EditCommand{title, edit}, read);
}

VerbResult create_document(const std::string& output, bool force, const GlobalOptions& options,
                           std::shared_ptr<const model::Mesh> mesh, const std::string& title,
                           const std::function<Status(ops::ChangeBuilder&)>& edit) {
  Progress writing(options, "writing " + output);
  auto store = format::create_document(output, std::move(mesh), change_meta(options, title), edit, force);
  if (!store) return report(store.error());
  warn_about(*store);
  writing.done();
  return ok;
}

}  // namespace sm::cli
