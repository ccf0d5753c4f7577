// scenemark log | undo | redo | save DOC: the history of a document.
#include <cstdio>
#include <ctime>
#include <iostream>

#include "cli/cli_support.hpp"
#include "cli/terminal_text.hpp"
#include "format/command_run.hpp"
#include "format/document_store.hpp"
#include "format/oplog.hpp"
#include "format/report_json.hpp"
#include "ops/summary.hpp"

namespace sm::cli {

namespace {

struct DocArgs {
  std::string document;
  bool json = false, oplog = false;
  std::size_t limit = 0;
};

std::string format_time(std::int64_t ms) {
  const std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%SZ", &tm);
  return buf;
}

// Opens for writing, runs `step` (undo or redo), and journals it.
VerbResult step(const std::string& path, const GlobalOptions& options, bool undo) {
  auto store = open_document(path, format::OpenMode::write, kWithoutGeometry);
  if (!store) return report(store.error());
  auto done = undo ? store->undo(change_meta(options, "")) : store->redo(change_meta(options, ""));
  if (!done) return report(done.error());
  std::printf("%s\n", terminal_text((*done)->title).c_str());
  return finish_edit(*store);
}

}  // namespace

Verb add_log(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<DocArgs>();
  CLI::App* cmd = app.add_subcommand("log", "List the changes of a document, newest last");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("-n,--limit", args->limit, "Show only the last N changes");
  cmd->add_flag("--json", args->json, "Print a JSON array");
  cmd->add_flag("--oplog", args->oplog, "Print the changes themselves as a JSON-lines op log (spec/oplog.md), for apply");
  return {cmd, [args]() -> VerbResult {
            auto store = open_document(args->document, format::OpenMode::read, kWithoutGeometry);
            if (!store) return report(store.error());
            const auto& changes = store->history().changes();
            const std::size_t first = args->limit && args->limit < changes.size() ? changes.size() - args->limit : 0;
            if (args->oplog) {
              format::write_oplog(std::cout, std::span(changes).subspan(first));
              return std::cout.flush() ? ok : report(Error(ErrorCode::io, "cannot write the op log to standard output"));
            }
            std::vector<ops::ChangeSummary> list;
            for (std::size_t i = first; i < changes.size(); ++i) list.push_back(ops::summarize(changes[i], i));
            if (args->json) {
              std::printf("%s\n", format::to_json(list).c_str());
              return ok;
            }
            for (const auto& c : list) {
              std::size_t ops = 0;
              for (const auto& [name, n] : c.ops) ops += n;
              std::printf("%5zu  %.8s  %s  %-12s %s%s  (%zu op%s)\n", c.index, c.id.c_str(), format_time(c.time_ms).c_str(),
                          terminal_text(c.author).c_str(), terminal_text(c.title).c_str(),
                          c.gesture.empty() ? "" : (" [" + terminal_text(c.gesture) + "]").c_str(), ops,
                          ops == 1 ? "" : "s");
              // HIST-40: who chose what for each conflict the merge resolved.
              for (const auto& r : changes[c.index].resolutions)
                std::printf("         resolved %.8s (%s) %s: %s%s, %s %s\n", r.conflict.c_str(), terminal_text(r.kind).c_str(),
                            terminal_text(r.entity).c_str(), terminal_text(r.choice).c_str(), r.by_prefer ? " (--prefer)" : "",
                            terminal_text(r.author).c_str(), format_time(r.time_ms).c_str());
            }
            return ok;
          }};
}

Verb add_undo(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<DocArgs>();
  CLI::App* cmd = app.add_subcommand("undo", "Undo the last change (recorded as a new change)");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  return {cmd, [args, &options]() -> VerbResult { return step(args->document, options, true); }};
}

Verb add_redo(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<DocArgs>();
  CLI::App* cmd = app.add_subcommand("redo", "Redo the last undone change");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  return {cmd, [args, &options]() -> VerbResult { return step(args->document, options, false); }};
}

Verb add_save(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<DocArgs>();
  CLI::App* cmd = app.add_subcommand("save", "Fold the journal into the document file");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  return {cmd, [args, &options]() -> VerbResult {
            auto store = open_document(args->document, format::OpenMode::write, kWithoutGeometry);
            if (!store) return report(store.error());
            Progress saving(options, "saving " + args->document);
            Status saved = store->save();
            if (!saved) return report(saved.error());
            saving.done();
            return ok;
          }};
}

}  // namespace sm::cli
