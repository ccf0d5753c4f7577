// scenemark info DOC: counts, labels, history and the file's state.
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.hpp"
#include "cli/terminal_text.hpp"
#include "format/document_store.hpp"
#include "format/report_json.hpp"
#include "ops/summary.hpp"

namespace sm::cli {

namespace {
struct InfoArgs {
  std::string document;
  bool json = false;
};

void print_text(const ops::DocumentSummary& s, const format::FileState& f) {
  std::printf("document      %s (%llu bytes)\n", f.path.c_str(), static_cast<unsigned long long>(f.file_bytes));
  std::printf("mesh          %zu vertices, %zu faces%s%s\n", s.vertices, s.faces, s.has_colors ? ", colours" : "",
              s.has_normals ? ", normals" : "");
  std::printf("hierarchy     %zu supervertices, %zu regions (%zu labelled)\n", s.supervertices, s.regions,
              s.labelled_regions);
  std::printf("labels        %zu", s.labels.size());
  for (std::size_t i = 0; i < s.labels.size(); ++i) std::printf("%s%s", i ? ", " : ": ", terminal_text(s.labels[i]).c_str());
  std::printf("\nframes        %zu (%zu with masks)\n", s.frames, s.masks);
  std::printf("history       %zu changes; undo: %s; redo: %s\n", s.changes,
              s.undo_title.empty() ? "-" : s.undo_title.c_str(), s.redo_title.empty() ? "-" : s.redo_title.c_str());
  std::printf("journal       %zu changes not yet saved (%llu bytes)%s%s\n", f.journaled_changes,
              static_cast<unsigned long long>(f.journal_bytes), f.journal_problem.empty() ? "" : "; ",
              f.journal_problem.c_str());
  std::printf("content hash  %s\n", model::id_to_hex(s.content_hash).c_str());
}
}  // namespace

Verb add_info(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Show what a document holds: counts, labels, history, file and journal");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  return {cmd, [args]() -> VerbResult {
            auto store = open_document(args->document, format::OpenMode::read, kWithoutGeometry);
            if (!store) return report(store.error());
            std::error_code ec;
            format::FileState file{args->document, std::filesystem::file_size(args->document, ec),
                                   store->journal_bytes(), store->journaled_changes(),
                                   store->journal_report().problem};
            const auto summary = ops::summarize(store->history());
            if (args->json)
              std::printf("%s\n", format::to_json(summary, file).c_str());
            else
              print_text(summary, file);
            return ok;
          }};
}

}  // namespace sm::cli
