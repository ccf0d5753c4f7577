// scenemark replay | verify DOC: prove that the document is what its history says.
#include <cstdio>

#include "cli/cli_support.hpp"
#include "format/document_store.hpp"
#include "format/verify.hpp"

namespace sm::cli {

namespace {
struct VerifyArgs {
  std::string document;
  bool json = false;
};
}  // namespace

Verb add_replay(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand("replay", "Rebuild the document from its base and compare content hashes");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  return {cmd, [args, &options]() -> VerbResult {
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            const auto& h = store->history();
            Progress replaying(options, "replaying " + std::to_string(h.version()) + " changes");
            auto replayed = h.replay();
            if (!replayed) return report(replayed.error());
            replaying.done();
            const auto want = h.current().content_hash(), got = replayed->content_hash();
            if (want != got) {
              std::fprintf(stderr, "scenemark: replay gives content hash %s, the document holds %s\n",
                           model::id_to_hex(got).c_str(), model::id_to_hex(want).c_str());
              return verification_failed;
            }
            std::printf("replayed %zu changes: content hash %s matches\n", h.version(), model::id_to_hex(got).c_str());
            return ok;
          }};
}

Verb add_verify(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand("verify", "Check file checksums, invariants, the journal and replay");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  return {cmd, [args]() -> VerbResult {
            const auto checks = format::verify_document(args->document);
            bool all = true;
            for (const auto& c : checks) all = all && c.ok;
            if (args->json) {
              std::printf("%s\n", format::to_json(checks).c_str());
            } else {
              for (const auto& c : checks) std::printf("%-11s %s  %s\n", c.name.c_str(), c.ok ? "ok    " : "FAILED", c.detail.c_str());
            }
            if (all) return ok;
            return checks.front().ok ? verification_failed : invalid_input;  // the file itself is unreadable
          }};
}

}  // namespace sm::cli
