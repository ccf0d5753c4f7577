// scenemark regions | merge | extract | split | label: refining the segmentation by hand (paper
// §6), one undoable change per command (spec/cli.md CLI-40 … CLI-45).
#include <cstdio>

#include "cli/cli_support.hpp"
#include "cli/stroke_options.hpp"
#include "format/document_store.hpp"
#include "format/report_json.hpp"
#include "ops/label_set.hpp"
#include "ops/refine.hpp"
#include "ops/region_table.hpp"

namespace sm::cli {

namespace {

std::string hex_list(const std::vector<ops::RegionId>& ids) {
  std::string out;
  for (const auto id : ids) out += (out.empty() ? "" : ", ") + region_hex(id);
  return out;
}

struct RefineArgs {
  std::string document;
  std::vector<std::string> regions;
  std::vector<std::uint32_t> supervertices;
  StrokeOptions stroke;
  double gamma = 0.05;
  std::string label, note, output, prefer;
  bool force = false;
  bool has_note = false, clear = false, json = false, members = false;
};

// The regions a command acts on: listed ids, else those under the stroke.
Result<std::vector<ops::RegionId>> chosen_regions(const model::Document& doc, const RefineArgs& a) {
  if (!a.regions.empty()) return parse_region_ids(a.regions);
  auto stroke = a.stroke.stroke();
  if (!stroke) return stroke.error();
  return ops::stroke_regions(doc, *stroke);
}

}  // namespace

Verb add_regions(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand("regions", "List the regions: id, supervertices, vertices, label, bounding box");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_flag("--json", args->json, "Print a JSON array");
  cmd->add_flag("--members", args->members, "With --json: each region's supervertex indices");
  return {cmd, [args]() -> VerbResult {
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            const auto rows = ops::region_rows(store->history().current(), args->members);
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
  cmd->add_option("-o,--output", args->output, "Merge documents into this file (spec/merge.md)");
  cmd->add_option("--prefer", args->prefer, "With -o: resolve conflicts towards ours or theirs")
      ->check(CLI::IsMember({"ours", "theirs"}));
  cmd->add_flag("--force", args->force, "With -o: replace OUT if it exists");
  cmd->add_flag("--json", args->json, "With -o: print the outcome and the conflicts as JSON");
  args->stroke.add_to(*cmd);
  return {cmd, [args, &options]() -> VerbResult {
            if (!args->output.empty()) {
              std::vector<std::string> documents{args->document};
              documents.insert(documents.end(), args->regions.begin(), args->regions.end());
              return merge_documents(documents, args->output, args->prefer, args->force, args->json, options);
            }
            return record_change(args->document, options, "Merge regions", [&](ops::ChangeBuilder& b) -> Result<std::string> {
              auto regions = chosen_regions(b.document(), *args);
              if (!regions) return regions.error();
              auto target = ops::merge_regions(b, *regions);
              if (!target) return target.error();
              return "merged " + hex_list(*regions) + " into " + region_hex(*target);
            });
          }};
}

Verb add_extract(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand("extract", "Take the supervertices under a stroke (or listed) out of their region");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("--supervertices", args->supervertices, "Supervertex indices (instead of a stroke)")->delimiter(',');
  args->stroke.add_to(*cmd);
  return {cmd, [args, &options]() -> VerbResult {
            return record_change(args->document, options, "Extract", [&](ops::ChangeBuilder& b) -> Result<std::string> {
              std::vector<model::SupervertexIndex> chosen(args->supervertices.begin(), args->supervertices.end());
              if (chosen.empty()) {
                auto stroke = args->stroke.stroke();
                if (!stroke) return stroke.error();
                auto under = ops::stroke_supervertices(b.document(), *stroke);
                if (!under) return under.error();
                chosen = *under;
              }
              const auto from = chosen.empty() || chosen[0] >= b.document().supervertex_count()
                                    ? ops::RegionId::none
                                    : b.document().region_of(chosen[0]);
              auto id = ops::extract_supervertices(b, chosen);
              if (!id) return id.error();
              return "extracted " + std::to_string(chosen.size()) + " supervertices of " + region_hex(from) + " as " + region_hex(*id);
            });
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
            return record_change(args->document, options, "Split region", [&](ops::ChangeBuilder& b) -> Result<std::string> {
              ops::SplitRequest request;
              request.gamma = args->gamma;
              if (!args->supervertices.empty()) {
                request.first = args->supervertices[0];
                request.last = args->supervertices[1];
              } else {
                auto stroke = args->stroke.stroke();
                if (!stroke) return stroke.error();
                auto vertices = ops::stroke_vertices(b.document(), *stroke);
                if (!vertices) return vertices.error();
                if (!b.document().is_segmented())
                  return Error(ErrorCode::precondition, "the document is not segmented (run segment first)");
                const auto& seg = *b.document().segmentation();
                request.first = seg.supervertex_of(vertices->front());
                request.last = seg.supervertex_of(vertices->back());
              }
              auto r = ops::split_region(b, request);
              if (!r) return r.error();
              return "split " + region_hex(r->region) + " (" + std::to_string(r->supervertices) + " supervertices) into it and " +
                     hex_list(r->created);
            });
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
            if (args->clear == !args->label.empty())
              return report(Error(ErrorCode::invalid_argument, "give a label, or --clear, not both"));
            return record_change(args->document, options, args->clear ? "Clear label" : "Label " + args->label,
                                 [&](ops::ChangeBuilder& b) -> Result<std::string> {
                                   auto regions = chosen_regions(b.document(), *args);
                                   if (!regions) return regions.error();
                                   ops::LabelId label = ops::LabelId::none;
                                   if (!args->clear) {
                                     auto found = ops::find_label(b.document(), args->label);
                                     if (!found) return found.error();
                                     label = *found;
                                   }
                                   for (const auto r : *regions)
                                     SM_TRY(ops::label_region(b, r, label, args->has_note ? std::optional(args->note) : std::nullopt));
                                   return (args->clear ? "cleared the label of " : "labelled " ) + hex_list(*regions) +
                                          (args->clear ? "" : " " + args->label);
                                 });
          }};
}

}  // namespace sm::cli
