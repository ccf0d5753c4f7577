#include "cli/cli_support.hpp"

#include <cstdio>
#include <cstdlib>

#include "format/document_store.hpp"
#include "format/scene_import.hpp"

namespace sm::cli {

int exit_code_for(const Error& error) {
  switch (error.code) {
    case ErrorCode::io: return io_error;
    case ErrorCode::conflict: return conflict;
    case ErrorCode::invalid_argument:
    case ErrorCode::out_of_range:
    case ErrorCode::not_found:
    case ErrorCode::already_exists:
    case ErrorCode::precondition:
    case ErrorCode::not_empty:
    case ErrorCode::corrupt_data:
    case ErrorCode::unsupported: return invalid_input;
  }
  return internal_error;
}

int report(const Error& error) {
  // A message may quote text with a NUL byte in it (CHG-5 refuses such text and says so): shown
  // as \0, so the terminal does not stop at it.
  std::string text = error.what();
  for (std::size_t at = 0; (at = text.find('\0', at)) != std::string::npos; at += 2) text.replace(at, 1, "\\0");
  std::fprintf(stderr, "scenemark: error: %s\n", text.c_str());
  return exit_code_for(error);
}

ops::ChangeMeta change_meta(const GlobalOptions& options, std::string title, std::string gesture) {
  std::string author = options.author;
  if (author.empty())
    if (const char* a = std::getenv("SCENEMARK_AUTHOR")) author = a;
  if (author.empty())
    if (const char* u = std::getenv("USER")) author = u;
  if (author.empty()) author = "unknown";
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return {author, std::chrono::duration_cast<std::chrono::milliseconds>(now).count(), std::move(title),
          std::move(gesture)};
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

Result<format::DocumentStore> open_document(const std::string& document, format::OpenMode mode) {
  auto store = format::DocumentStore::open(document, mode);
  if (store) warn_about(*store);
  return store;
}

VerbResult finish_edit(format::DocumentStore& store, const std::optional<Error>& failure) {
  Status folded = store.journaled_changes() > 0 ? store.save() : Status{};
  if (failure) {
    if (!folded) std::fprintf(stderr, "scenemark: error: %s\n", folded.error().what().c_str());
    return report(*failure);
  }
  return folded ? ok : report(folded.error());
}

VerbResult record_change(const std::string& document, const GlobalOptions& options, const std::string& title,
                         const std::function<Result<std::string>(ops::ChangeBuilder&)>& edit) {
  auto store = open_document(document, format::OpenMode::write);
  if (!store) return report(store.error());
  std::string said;
  bool unchanged = false;
  auto done = store->edit(change_meta(options, title), [&](ops::ChangeBuilder& b) -> Status {
    auto r = edit(b);
    if (!r) return r.error();
    said = *r;
    unchanged = b.empty();
    if (unchanged) return Error(ErrorCode::precondition, "nothing changed");  // aborts the edit: no empty change
    return {};
  });
  if (unchanged) {
    std::printf("%s: already so, nothing recorded\n", said.c_str());
    return ok;
  }
  if (!done) return report(done.error());
  std::printf("%s (change %zu: %zu ops)\n", said.c_str(), store->history().changes().size() - 1, (*done)->ops.size());
  return finish_edit(*store);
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
