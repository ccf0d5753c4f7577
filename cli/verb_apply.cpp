// scenemark apply DOC CHANGES.jsonl: commit changes from a text op log, all or none.
#include <cstdio>

#include "cli/cli_support.hpp"
#include "format/document_store.hpp"
#include "format/input_file.hpp"
#include "format/oplog.hpp"
#include "ops/uuid_generator.hpp"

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
            auto in = format::InputStream::open(args->changes);
            if (!in) return report(in.error());
            auto changes = format::read_oplog(**in);
            if (!changes) return report(changes.error().within(args->changes));
            auto store = format::DocumentStore::open(args->document, format::OpenMode::write);
            if (!store) return report(store.error());

            // Scripts may leave id and parent nil: a fresh id, and the head it lands on.
            auto ids = ops::UuidGenerator::random();
            model::Uuid head = store->history().head();
            model::Document trial = store->history().current();
            for (std::size_t i = 0; i < changes->size(); ++i) {
              auto& c = (*changes)[i];
              if (c.id.is_nil()) c.id = ids.next();
              if (c.parent.is_nil()) c.parent = head;
              if (c.author.empty()) c.author = change_meta(options, "").author;
              if (c.time_ms == 0) c.time_ms = change_meta(options, "").time_ms;
              const std::string where = args->changes + ": change " + std::to_string(i + 1);
              if (c.parent != head)
                return report(Error(ErrorCode::conflict, "follows " + c.parent.to_string() + ", but the head is " +
                                                             head.to_string(), where));
              Status valid = ops::apply_change(trial, c);
              if (!valid) return report(valid.error().within(where));
              head = c.id;
            }
            for (auto& c : *changes) {
              auto committed = store->commit(std::move(c));
              if (!committed) return report(committed.error());
            }
            Status folded = store->save_if_journal_large();
            if (!folded) return report(folded.error());
            std::printf("applied %zu change%s\n", changes->size(), changes->size() == 1 ? "" : "s");
            return ok;
          }};
}

}  // namespace sm::cli
