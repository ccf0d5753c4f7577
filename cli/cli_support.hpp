#pragma once
// What every verb of the scenemark command shares: exit codes (spec/cli.md), error
// reporting, change metadata, progress on stderr.

#include <CLI/CLI.hpp>

#include <chrono>
#include <optional>
#include <string>

#include "format/document_store.hpp"
#include "ops/change.hpp"
#include "ops/change_builder.hpp"
#include "ops/exit_codes.hpp"
#include "ops/refine_commands.hpp"

namespace sm::cli {

enum Exit : int {
  ok = int(ops::ExitCode::ok),
  internal_error = int(ops::ExitCode::internal_error),
  usage = int(ops::ExitCode::usage),
  io_error = int(ops::ExitCode::io_error),
  invalid_input = int(ops::ExitCode::invalid_input),
  conflict = int(ops::ExitCode::conflict),
  verification_failed = int(ops::ExitCode::verification_failed),
};

// The exit code an error of this kind leads to.
int exit_code_for(const Error& error);
// Prints "scenemark: error: …" on stderr and returns the exit code for it.
int report(const Error& error);

// A verb's result: an exit code (its message already printed).
using VerbResult = int;

struct GlobalOptions {
  std::string author;  // --author, else ops::default_author() (CLI-80)
  bool quiet = false;  // --quiet: no progress on stderr
};

// Who and when, for a change the command is about to make.
ops::ChangeMeta change_meta(const GlobalOptions& options, std::string title, std::string gesture = "");

// "reading mesh … 0.42 s" on stderr, for long work; silent with --quiet.
class Progress {
 public:
  Progress(const GlobalOptions& options, std::string what);
  ~Progress();
  void done(const std::string& detail = "");

 private:
  bool quiet_;
  bool finished_ = false;
  std::string what_;
  std::chrono::steady_clock::time_point start_;
};

// Opens a document (FMT-40 …), telling the user on stderr what was found beside it: a damaged
// journal (recovered, or set aside by a writer), temporaries of interrupted saves (FMT-47).
// `read`: kWithoutGeometry for a verb that uses no vertex or face (FMT-81).
Result<format::DocumentStore> open_document(const std::string& document, format::OpenMode mode,
                                            const format::ReadOptions& read = {});
// Opens each of `documents` to read (as open_document does), in order; the first that fails is
// the error.
Result<std::vector<format::DocumentStore>> open_documents(const std::vector<std::string>& documents);
// What a verb opens with when it needs no geometry (labels, label by region, undo, redo, info,
// log, save, frames, apply): the mesh section stays compressed unless something uses it after all.
inline constexpr format::ReadOptions kWithoutGeometry{.defer_mesh = true};
// Prints the store's findings as "scenemark: warning: …" lines (also after create).
void warn_about(const format::DocumentStore& store);

// Ends a verb that edited `store`: folds the journal into the file, so the document is one
// whole file again when the command returns (spec/cli.md CLI-20: `cp doc.smk` copies the edit).
// `failure` is the verb's own error, reported after the fold (which keeps what was committed).
VerbResult finish_edit(format::DocumentStore& store, const std::optional<Error>& failure = std::nullopt);

// Opens `document` for writing and records what `edit` adds as one change titled `title`. `edit`
// returns the line that tells the user what it did; it is printed with the change it made
// ("… (change 12: 3 ops)"). Nothing is recorded when `edit` fails or adds nothing.
VerbResult record_change(const std::string& document, const GlobalOptions& options, const std::string& title,
                         const std::function<Result<std::string>(ops::ChangeBuilder&)>& edit,
                         const format::ReadOptions& read = {});
// The same for a command the Python module shares (ops/refine_commands.hpp, format/command_run.hpp).
VerbResult record_change(const std::string& document, const GlobalOptions& options, const ops::EditCommand& command,
                         const format::ReadOptions& read = {});

// A new document at `output` over `mesh`, its first change titled `title` made by `edit`, saved
// with progress on stderr: what every importing verb ends with.
VerbResult create_document(const std::string& output, bool force, const GlobalOptions& options,
                           std::shared_ptr<const model::Mesh> mesh, const std::string& title,
                           const std::function<Status(ops::ChangeBuilder&)>& edit);

// Each verb registers its subcommand; `run` is set to what the verb does once parsed.
struct Verb {
  CLI::App* command = nullptr;
  std::function<VerbResult()> run;
};

Verb add_import(CLI::App& app, const GlobalOptions& options);
Verb add_info(CLI::App& app, const GlobalOptions& options);
Verb add_export(CLI::App& app, const GlobalOptions& options);
Verb add_log(CLI::App& app, const GlobalOptions& options);
Verb add_undo(CLI::App& app, const GlobalOptions& options);
Verb add_redo(CLI::App& app, const GlobalOptions& options);
Verb add_apply(CLI::App& app, const GlobalOptions& options);
Verb add_replay(CLI::App& app, const GlobalOptions& options);
Verb add_verify(CLI::App& app, const GlobalOptions& options);
Verb add_save(CLI::App& app, const GlobalOptions& options);
Verb add_render(CLI::App& app, const GlobalOptions& options);
Verb add_generate(CLI::App& app, const GlobalOptions& options);
Verb add_segment(CLI::App& app, const GlobalOptions& options);
Verb add_eval(CLI::App& app, const GlobalOptions& options);
Verb add_regions(CLI::App& app, const GlobalOptions& options);
Verb add_merge(CLI::App& app, const GlobalOptions& options);
Verb add_extract(CLI::App& app, const GlobalOptions& options);
Verb add_split(CLI::App& app, const GlobalOptions& options);
Verb add_label(CLI::App& app, const GlobalOptions& options);
Verb add_labels(CLI::App& app, const GlobalOptions& options);
Verb add_diff(CLI::App& app, const GlobalOptions& options);
Verb add_blame(CLI::App& app, const GlobalOptions& options);
Verb add_dataset(CLI::App& app, const GlobalOptions& options);  // cli/verb_dataset.cpp

}  // namespace sm::cli
