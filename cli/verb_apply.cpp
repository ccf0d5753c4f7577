// scenemark apply DOC CHANGES.jsonl: commit changes from a text op log, all or none.
#include <cstdio>

#include "cli/cli_support.hpp"
#include "format/command_run.hpp"
#include "format/document_store.hpp"

namespace sm::cli {

namespace {
struct ApplyArgs {
  std::string document, changes;
};
}  // namespace

Verb add_apply(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<ApplyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "apply", "Commit the changes of a JSON-lines op log (spec/oplog.md); all are validated before any is kept");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("changes", args->changes, "Op log, one JSON change per line")->required();
  return {cmd, [args, &options]() -> VerbResult {
            auto changes = format::read_oplog_file(args->changes);
            if (!changes) return report(changes.error());
            auto store = open_document(args->document, format::OpenMode::write);
            if (!store) return report(store.error());
            // What was committed before a failure is folded into the file all the same (CLI-20).
            auto applied = format::apply_oplog(*store, std::move(*changes), change_meta(options, ""), args->changes);
            if (!applied) return finish_edit(*store, applied.error());
            if (int folded = finish_edit(*store); folded != ok) return folded;
            std::printf("applied %zu change%s\n", *applied, *applied == 1 ? "" : "s");
            return ok;
          }};
}

}  // namespace sm::cli
