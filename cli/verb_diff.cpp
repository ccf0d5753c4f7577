// scenemark diff | blame: two annotators' work side by side and attributed (spec/merge.md,
// spec/cli.md CLI-50 … CLI-53); merging whole documents is cli/verb_merge.cpp.
#include <cstdio>
#include <ctime>

#include "cli/cli_support.hpp"
#include "cli/terminal_text.hpp"
#include "cli/stroke_options.hpp"
#include "format/document_store.hpp"
#include "format/report_json.hpp"
#include "ops/blame.hpp"
#include "ops/diff.hpp"

namespace sm::cli {

namespace {

struct DiffArgs {
  std::string a, b, document, region;
  bool json = false, verbose = false;
};

void print_diff(const ops::DocumentDiff& d, bool verbose) {
  if (d.empty()) {
    std::printf("no differences\n");
    return;
  }
  if (d.shared_history)
    std::printf("shared history: %zu changes; then %zu only in A, %zu only in B\n", d.shared_changes, d.only_a.size(),
                d.only_b.size());
  else
    std::printf("no shared history: regions matched by vertex overlap, labels by name\n");
  for (const auto& c : d.only_a) std::printf("  A  %5zu  %-12s %s\n", c.index, terminal_text(c.author).c_str(), terminal_text(c.title).c_str());
  for (const auto& c : d.only_b) std::printf("  B  %5zu  %-12s %s\n", c.index, terminal_text(c.author).c_str(), terminal_text(c.title).c_str());
  if (!d.same_segmentation) std::printf("segmentation differs (moves are counted in vertices)\n");
  for (const auto id : d.removed) std::printf("region removed   %s\n", region_hex(id).c_str());
  for (const auto id : d.added) std::printf("region added     %s\n", region_hex(id).c_str());
  for (const auto& r : d.relabelled)
    std::printf("relabelled       %s: %s -> %s%s%s\n", region_hex(r.a).c_str(), r.label_a.empty() ? "-" : terminal_text(r.label_a).c_str(),
                r.label_b.empty() ? "-" : terminal_text(r.label_b).c_str(), r.note_a == r.note_b ? "" : ", note changed",
                r.a == r.b ? "" : (" (B: " + region_hex(r.b) + ")").c_str());
  for (const auto& m : d.moved) {
    std::printf("moved            %zu supervertices (%llu vertices) %s -> %s\n", m.supervertices.size(),
                static_cast<unsigned long long>(m.vertices), region_hex(m.from).c_str(), region_hex(m.to).c_str());
    if (verbose && !m.supervertices.empty()) {
      std::printf("                ");
      for (const auto s : m.supervertices) std::printf(" %u", s);
      std::printf("\n");
    }
  }
  for (const auto& l : d.labels)
    std::printf("label %-10s %s%s%s\n", l.what.c_str(), terminal_text(l.name_a).c_str(),
                l.name_a.empty() || l.name_b.empty() ? "" : " -> ", l.name_b == l.name_a ? "" : terminal_text(l.name_b).c_str());
  for (const auto& f : d.frames_removed) std::printf("frame removed    %s\n", f.c_str());
  for (const auto& f : d.frames_added) std::printf("frame added      %s\n", f.c_str());
  for (const auto& [f, n] : d.mask_tiles_changed) std::printf("mask of %s: %zu tiles differ\n", f.c_str(), n);
  for (const auto& k : d.metadata_changed) std::printf("metadata         %s\n", terminal_text(k).c_str());
}

}  // namespace

Verb add_diff(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<DiffArgs>();
  CLI::App* cmd = app.add_subcommand("diff", "What differs between two documents over one mesh");
  cmd->add_option("a", args->a, "Document A (.smk)")->required();
  cmd->add_option("b", args->b, "Document B (.smk)")->required();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_flag("-v,--verbose", args->verbose, "List the supervertices moved");
  return {cmd, [args]() -> VerbResult {
            auto a = open_document(args->a, format::OpenMode::read);
            if (!a) return report(a.error());
            auto b = open_document(args->b, format::OpenMode::read);
            if (!b) return report(b.error());
            auto d = ops::diff(a->history(), b->history());
            if (!d) return report(d.error());
            if (args->json)
              std::printf("%s\n", format::to_json(*d, args->verbose).c_str());
            else
              print_diff(*d, args->verbose);
            return ok;
          }};
}

Verb add_blame(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<DiffArgs>();
  CLI::App* cmd = app.add_subcommand("blame", "Which change last touched each region and label");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("--region", args->region, "Only this region (16 hex digits)");
  cmd->add_flag("--json", args->json, "Print a JSON array");
  return {cmd, [args]() -> VerbResult {
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            auto lines = ops::blame(store->history());
            if (!args->region.empty()) {
              std::erase_if(lines, [&](const ops::BlameLine& l) { return l.entity != "region " + args->region; });
              if (lines.empty())
                return report(Error(ErrorCode::not_found, "unknown region " + args->region + " (see `scenemark regions`)"));
            }
            if (args->json) {
              std::printf("%s\n", format::to_json(lines).c_str());
              return ok;
            }
            for (const auto& l : lines)
              std::printf("%-24s %5zu %.8s  %-14s %s%s\n", l.entity.c_str(), l.change_index, l.change_id.c_str(),
                          terminal_text(l.author).c_str(), terminal_text(l.title).c_str(), l.via_merge ? "  (via merge)" : "");
            return ok;
          }};
}

}  // namespace sm::cli
