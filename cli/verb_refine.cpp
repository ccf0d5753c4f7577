// scenemark regions | merge | extract | split | label: refining the segmentation by hand (paper
// §6), one undoable change per command (spec/cli.md CLI-40 … CLI-45).
#include <cstdio>

#include "cli/cli_support.hpp"
#include "cli/merge_verbs.hpp"
#include "cli/stroke_options.hpp"
#include "format/document_store.hpp"
#include "format/report_json.hpp"
#include "ops/refine_commands.hpp"
#include "ops/region_table.hpp"

namespace sm::cli {

namespace {

struct RefineArgs {
  std::string document;
  std::vector<std::string> regions;
  std::vector<std::uint32_t> supervertices;
  StrokeOptions stroke;
  double gamma = 0.05;
  std::string label, note, output, prefer;
  bool force = false;
  bool has_note = false, clear = false, json = false, members = false, ids = false;
  DocumentMergeArgs merging;  // merge with -o, --continue or --abort: whole documents
};

// What merge and label act on: listed ids (unique prefixes, resolved against the document by the
// command, CLI-44), else the stroke (its options checked here).
Result<ops::RegionChoice> region_choice(const RefineArgs& a) {
  ops::RegionChoice choice;
  if (!a.regions.empty()) {
    choice.region_texts = a.regions;
    return choice;
  }
  auto stroke = a.stroke.stroke();
  if (!stroke) return stroke.error();
  choice.stroke = *stroke;
  return choice;
}

}  // namespace

Verb add_regions(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand("regions", "List the regions: id, supervertices, vertices, label, bounding box");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_flag("--json", args->json, "Print a JSON array");
  cmd->add_flag("--members", args->members, "With --json: each region's supervertex indices");
  cmd->add_flag("--ids", args->ids, "Only the ids, comma-separated on one line (for --template, --region, --object)");
  args->stroke.add_to(*cmd);
  return {cmd, [args]() -> VerbResult {
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            const auto& doc = store->history().current();
            auto rows = ops::region_rows(doc, args->members);
            if (args->stroke.given()) {  // CLI-45: only the regions under the stroke, in the stroke's order
              auto stroke = args->stroke.stroke();
              if (!stroke) return report(stroke.error());
              auto under = ops::stroke_regions(doc, *stroke);
              if (!under) return report(under.error());
              std::vector<ops::RegionRow> chosen;
              for (const auto id : *under)
                for (const auto& r : rows)
                  if (r.id == id) chosen.push_back(r);
              rows = std::move(chosen);
            }
            if (args->ids) {
              std::string line;
              for (const auto& r : rows) line += (line.empty() ? "" : ",") + region_hex(r.id);
              std::printf("%s\n", line.c_str());
              return ok;
            }
            if (args->json) {
              std::printf("%s\n", format::to_json(rows).c_str());
              return ok;
            }
            std::printf("%-16s %8s %10s  %-20s %s\n", "region", "supervx", "vertices", "label", "bounds (min .. max, m)");
            for (const auto& r : rows) {
              std::printf("%-16s %8zu %10llu  %-20s", region_hex(r.id).c_str(), r.supervertices,
                          static_cast<unsigned long long>(r.vertices), r.label.empty() ? "-" : r.label.c_str());
              if (!r.bounds.isEmpty())
                std::printf(" %.2f %.2f %.2f .. %.2f %.2f %.2f", r.bounds.min().x(), r.bounds.min().y(), r.bounds.min().z(),
                            r.bounds.max().x(), r.bounds.max().y(), r.bounds.max().z());
              std::printf("%s%s\n", r.note.empty() ? "" : "  # ", r.note.c_str());
            }
            return ok;
          }};
}

Verb add_merge(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Merge the regions under a stroke (or listed) into one; with -o, merge documents: [BASE] OURS THEIRS -o OUT");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("regions", args->regions, "Region ids (instead of a stroke); with -o, the other documents");
  args->merging.add_to(*cmd);
  args->stroke.add_to(*cmd);
  return {cmd, [args, &options]() -> VerbResult {
            if (args->merging.wanted()) {
              std::vector<std::string> documents{args->document};
              documents.insert(documents.end(), args->regions.begin(), args->regions.end());
              return merge_documents(documents, args->merging, options);
            }
            auto choice = region_choice(*args);
            if (!choice) return report(choice.error());
            return record_change(args->document, options, ops::merge_command(std::move(*choice)));
          }};
}

Verb add_extract(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand("extract", "Take the supervertices under a stroke (or listed) out of their region");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("--supervertices", args->supervertices, "Supervertex indices (instead of a stroke)")->delimiter(',');
  args->stroke.add_to(*cmd);
  return {cmd, [args, &options]() -> VerbResult {
            std::optional<ops::Stroke> stroke;
            if (args->supervertices.empty()) {
              auto given = args->stroke.stroke();
              if (!given) return report(given.error());
              stroke = *given;
            }
            return record_change(args->document, options,
                                 ops::extract_command({args->supervertices.begin(), args->supervertices.end()}, stroke));
          }};
}

Verb add_split(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand("split", "Split a region along a stroke: its ends land in different regions (§6)");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("--supervertices", args->supervertices, "The two ends as supervertex indices: A,B (instead of a stroke)")
      ->delimiter(',')
      ->expected(2);
  args->stroke.add_to(*cmd);
  cmd->add_option("--gamma", args->gamma, "Potts weight of the split's MRF (default 0.05)");
  return {cmd, [args, &options]() -> VerbResult {
            std::optional<std::pair<model::SupervertexIndex, model::SupervertexIndex>> ends;
            std::optional<ops::Stroke> stroke;
            if (!args->supervertices.empty()) {
              ends.emplace(args->supervertices[0], args->supervertices[1]);
            } else {
              auto given = args->stroke.stroke();
              if (!given) return report(given.error());
              stroke = *given;
            }
            return record_change(args->document, options, ops::split_command(ends, stroke, args->gamma));
          }};
}

Verb add_label(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand("label", "Give the regions under a stroke (or listed) a semantic label");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("label", args->label, "Label name or id (see `labels list`)");
  cmd->add_option("--region", args->regions, "Region id (instead of a stroke); repeatable");
  cmd->add_option("--note", args->note, "Instance note (e.g. \"chair 3\")")->each([args](const std::string&) { args->has_note = true; });
  cmd->add_flag("--clear", args->clear, "Remove the label instead");
  args->stroke.add_to(*cmd);
  return {cmd, [args, &options]() -> VerbResult {
            auto choice = region_choice(*args);
            if (!choice) return report(choice.error());
            // Listed regions need no geometry; a stroke picks them on the mesh (FMT-81).
            const bool by_region = !args->regions.empty();
            return record_change(args->document, options,
                                 ops::label_command(std::move(*choice), args->label,
                                                    args->has_note ? std::optional(args->note) : std::nullopt, args->clear),
                                 by_region ? kWithoutGeometry : format::ReadOptions{});
          }};
}

}  // namespace sm::cli
