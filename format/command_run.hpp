#pragma once
// How a command changes a stored document, the one path of the CLI's editing verbs and the
// Python module's edit session (spec/python.md PY-1, PY-30, PY-31): the change it makes is
// committed and journaled through the store, an edit that changes nothing records nothing, and
// as the command ends the store is saved by the rule of FMT-44.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "format/document_store.hpp"
#include "ops/command_requests.hpp"
#include "ops/refine_commands.hpp"

namespace sm::format {

// Who makes the changes when nobody says: ops::default_author() (CLI-80).
std::string default_author();
// `author` (default_author() when empty) and now, with `title`.
ops::ChangeMeta change_meta(std::string author, std::string title, std::string gesture = "");

// What a command did: the line that tells it, and the change it recorded (null: the document was
// already so and nothing was recorded, PY-30).
struct CommandOutcome {
  std::string said;
  const ops::Change* change = nullptr;
};
// Runs `command` as one change with `meta` (its title is the command's).
Result<CommandOutcome> run_command(DocumentStore& store, ops::ChangeMeta meta, const ops::EditCommand& command);

// The op log in the file at `path` (spec/oplog.md); errors name the file.
Result<std::vector<ops::Change>> read_oplog_file(const std::string& path);
// Commits the changes of an op log, all or none. Changes that leave id, parent, author or
// time unset get a fresh id, the head they land on, `meta`'s author and time. Every change is
// validated on a trial copy before any is kept; errors name `source` and the change ("changes.jsonl:
// change 3: …"). Returns how many were committed.
Result<std::size_t> apply_oplog(DocumentStore& store, std::vector<ops::Change> changes, const ops::ChangeMeta& meta,
                                const std::string& source);

// The folder a document's frame image paths are relative to.
std::filesystem::path document_folder(const std::filesystem::path& document);
// The `project` command (paper §8), its frames' images read under `image_folder` (the document's
// folder, or the --image-root the user gave; a relink's root applies under it, FR2D-51); `report`
// hears what it did and must outlive the command.
// Raising `cancel` stops it after the frames under way, and nothing is recorded.
ops::EditCommand project_command(const std::filesystem::path& image_folder, ops::ProjectRequest request,
                                 ops::FrameProgress progress, ops::ProjectReport& report,
                                 const std::atomic<bool>* cancel = nullptr);

// An importer's warnings with --strict: an error that stops before anything is written.
Status refuse_warnings(const std::vector<std::string>& warnings, bool strict);

// What every editing command does as it ends: folds the journal into the file (CLI-20), so the
// document is a whole file when the command returns.
Status finish_command(DocumentStore& store);

}  // namespace sm::format
