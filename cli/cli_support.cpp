#include "cli/cli_support.hpp"

#include <cstdio>
#include <cstdlib>

#include "cli/terminal_text.hpp"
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
  std::fprintf(stderr, "scenemark: error: %s\n", terminal_lines(error.what()).c_str());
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

VerbResult record_change(const std::string& document, const GlobalOptions& options, const std::string& title,
                         const std::function<Result<std::string>(ops::ChangeBuilder&)>& edit) {
  auto store = format::DocumentStore::open(document, format::OpenMode::write);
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
    std::printf("%s: already so, nothing recorded\n", terminal_text(said).c_str());
    return ok;
  }
  if (!done) return report(done.error());
  std::printf("%s (change %zu: %zu ops)\n", terminal_text(said).c_str(), store->history().changes().size() - 1, (*done)->ops.size());
  Status folded = store->save_if_journal_large();
  return folded ? ok : report(folded.error());
}

VerbResult create_document(const std::string& output, bool force, const GlobalOptions& options,
                           std::shared_ptr<const model::Mesh> mesh, const std::string& title,
                           const std::function<Status(ops::ChangeBuilder&)>& edit) {
  Progress writing(options, "writing " + output);
  auto store = format::create_document(output, std::move(mesh), change_meta(options, title), edit, force);
  if (!store) return report(store.error());
  writing.done();
  return ok;
}

}  // namespace sm::cli
