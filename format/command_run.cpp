#include "format/command_run.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "format/frame_images.hpp"
#include "format/input_file.hpp"
#include "format/oplog.hpp"
#include "ops/author.hpp"
#include "ops/uuid_generator.hpp"

namespace sm::format {

std::string default_author() { return ops::default_author(); }

ops::ChangeMeta change_meta(std::string author, std::string title, std::string gesture) {
  if (author.empty()) author = default_author();
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return {std::move(author), std::chrono::duration_cast<std::chrono::milliseconds>(now).count(), std::move(title),
          std::move(gesture)};
}

Result<CommandOutcome> run_command(DocumentStore& store, ops::ChangeMeta meta, const ops::EditCommand& command) {
  meta.title = command.title;
  CommandOutcome outcome;
  bool unchanged = false;
  auto done = store.edit(meta, [&](ops::ChangeBuilder& b) -> Status {
    auto said = command.edit(b);
    if (!said) return said.error();
    outcome.said = std::move(*said);
    unchanged = b.empty();
    if (unchanged) return Error(ErrorCode::precondition, "nothing changed");  // aborts the edit: no empty change
    return {};
  });
  if (unchanged) return outcome;
  if (!done) return done.error();
  outcome.change = *done;
  return outcome;
}

Result<std::vector<ops::Change>> read_oplog_file(const std::string& path) {
  auto in = InputStream::open(path);  // FMT-70: a regular file, never a FIFO
  if (!in) return in.error();
  auto changes = read_oplog(**in);
  if (!changes) return changes.error().within(path);
  return changes;
}

Result<std::size_t> apply_oplog(DocumentStore& store, std::vector<ops::Change> changes, const ops::ChangeMeta& meta,
                                const std::string& source) {
  // Scripts may leave id and parent nil: a fresh id, and the head it lands on.
  auto ids = ops::UuidGenerator::random();
  model::Uuid head = store.history().head();
  model::Document trial = store.history().current();
  for (std::size_t i = 0; i < changes.size(); ++i) {
    auto& c = changes[i];
    if (c.id.is_nil()) c.id = ids.next();
    if (c.parent.is_nil()) c.parent = head;
    if (c.author.empty()) c.author = meta.author;
    if (c.time_ms == 0) c.time_ms = meta.time_ms;
    const std::string where = source + ": change " + std::to_string(i + 1);
    if (c.parent != head)
      return Error(ErrorCode::conflict, "follows " + c.parent.to_string() + ", but the head is " + head.to_string(), where);
    Status valid = ops::apply_change(trial, c);
    if (!valid) return valid.error().within(where);
    head = c.id;
  }
  for (auto& c : changes) {
    auto committed = store.commit(std::move(c));
    if (!committed) return committed.error();
  }
  return changes.size();
}

std::filesystem::path document_folder(const std::filesystem::path& document) {
  return std::filesystem::absolute(document).lexically_normal().parent_path();
}

ops::EditCommand project_command(const std::filesystem::path& image_folder, ops::ProjectRequest request,
                                 ops::FrameProgress progress, ops::ProjectReport& report,
                                 const std::atomic<bool>* cancel) {
  std::string title = ops::project_title(request);
  return {std::move(title), [folder = image_folder, request = std::move(request), progress = std::move(progress),
                             &report, cancel](ops::ChangeBuilder& b) -> Result<std::string> {
            auto r = ops::project_masks(b, request, frame_image_source(folder, b.document()), progress, cancel);
            if (!r) return r.error();
            report = *r;
            return std::to_string(r->frames) + " frame masks" +
                   (request.align ? " (" + std::to_string(r->contours) + " contours aligned)" : std::string());
          }};
}

Status refuse_warnings(const std::vector<std::string>& warnings, bool strict) {
  if (strict && !warnings.empty())
    return Error(ErrorCode::invalid_argument,
                 std::to_string(warnings.size()) + " warnings, and --strict makes them errors; nothing was written");
  return {};
}

// CLI-20: a command that returns to the shell leaves a whole file (the journal folded in), so a
// copy or backup of the document holds its edits.
Status finish_command(DocumentStore& store) { return store.journaled_changes() > 0 ? store.save() : Status{}; }

}  // namespace sm::format
