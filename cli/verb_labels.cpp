// scenemark labels list | create | rename | recolor | delete | load: the document's label vocabulary
// (spec/cli.md CLI-46).
#include <cstdio>

#include "cli/cli_support.hpp"
#include "cli/terminal_text.hpp"
#include "format/document_store.hpp"
#include "format/label_specs.hpp"
#include "format/label_table.hpp"
#include "format/report_json.hpp"
#include "ops/label_set.hpp"

namespace sm::cli {

namespace {

struct LabelsArgs {
  std::string document, name, new_name, color, table;
  std::optional<int> nyu40, scannet;
  bool json = false;
};

Result<model::Rgb8> parse_color(const std::string& text) {
  std::string hex = !text.empty() && text[0] == '#' ? text.substr(1) : text;
  unsigned r = 0, g = 0, b = 0;
  char tail = 0;
  if (hex.size() != 6 || std::sscanf(hex.c_str(), "%2x%2x%2x%c", &r, &g, &b, &tail) != 3)
    return Error(ErrorCode::invalid_argument, "colour \"" + text + "\" is not RRGGBB hex");
  return model::Rgb8{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
}

void add_document(CLI::App* cmd, LabelsArgs& a) { cmd->add_option("document", a.document, "Document (.smk)")->required(); }

}  // namespace

Verb add_labels(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<LabelsArgs>();
  CLI::App* cmd = app.add_subcommand("labels", "List and edit the label vocabulary");
  cmd->require_subcommand(1);
  CLI::App* list = cmd->add_subcommand("list", "List the labels with their classes and how many regions carry each");
  add_document(list, *args);
  list->add_flag("--json", args->json, "Print a JSON array");
  CLI::App* create = cmd->add_subcommand("create", "Create a label");
  add_document(create, *args);
  create->add_option("name", args->name, "Name (unique)")->required();
  create->add_option("--color", args->color, "RRGGBB (default: the NYU40 palette, else from the name)");
  create->add_option("--nyu40", args->nyu40, "NYU40 class id, 1 … 40")->check(CLI::Range(0, 40));
  create->add_option("--scannet", args->scannet, "ScanNet label-map id")->check(CLI::NonNegativeNumber);
  CLI::App* rename = cmd->add_subcommand("rename", "Rename a label");
  add_document(rename, *args);
  rename->add_option("name", args->name, "Label name or id")->required();
  rename->add_option("new_name", args->new_name, "New name")->required();
  CLI::App* recolor = cmd->add_subcommand("recolor", "Change a label's colour");
  add_document(recolor, *args);
  recolor->add_option("name", args->name, "Label name or id")->required();
  recolor->add_option("color", args->color, "RRGGBB")->required();
  CLI::App* load = cmd->add_subcommand("load", "Create or update labels from a ScanNet label TSV (v1 or v2) or a plain list");
  add_document(load, *args);
  load->add_option("table", args->table, "scannet(v2)-labels.combined.tsv, or one label name per line")->required();
  CLI::App* remove = cmd->add_subcommand("delete", "Delete a label (no region may carry it)");
  add_document(remove, *args);
  remove->add_option("name", args->name, "Label name or id")->required();

  return {cmd, [=, &options]() -> VerbResult {
            if (list->parsed()) {
              auto store = open_document(args->document, format::OpenMode::read, kWithoutGeometry);
              if (!store) return report(store.error());
              const auto& doc = store->history().current();
              if (args->json) {
                std::printf("%s\n", format::labels_to_json(doc).c_str());
                return ok;
              }
              for (const auto& [id, label] : doc.labels())
                std::printf("%s  #%02x%02x%02x  nyu40 %-3s scannet %-5s %s\n", model::id_to_hex(raw(id)).c_str(), label.color[0],
                            label.color[1], label.color[2], label.nyu40_id ? std::to_string(*label.nyu40_id).c_str() : "-",
                            label.scannet_id ? std::to_string(*label.scannet_id).c_str() : "-", terminal_text(label.name).c_str());
              return ok;
            }
            if (create->parsed()) {
              ops::LabelSpec spec{args->name, std::nullopt, args->nyu40, args->scannet};
              if (!args->color.empty()) {
                auto c = parse_color(args->color);
                if (!c) return report(c.error());
                spec.color = *c;
              }
              return record_change(args->document, options, ops::create_label_command(std::move(spec)), kWithoutGeometry);
            }
            if (load->parsed()) {
              auto table = format::read_label_table(args->table);
              if (!table) return report(table.error());
              const std::vector<ops::LabelSpec> specs = format::label_specs(*table);  // REF-33
              return record_change(args->document, options, "Load labels from " + args->table,
                                   [&](ops::ChangeBuilder& b) -> Result<std::string> {
                                     auto r = ops::import_labels(b, specs);
                                     if (!r) return r.error();
                                     return "labels from " + args->table + " (" + format::to_string(table->kind()) +
                                            "): " + std::to_string(r->created) + " created, " + std::to_string(r->updated) +
                                            " updated, " + std::to_string(r->unchanged) + " unchanged";
                                   }, kWithoutGeometry);
            }
            const std::string title = rename->parsed() ? "Rename label " : recolor->parsed() ? "Recolour label " : "Delete label ";
            return record_change(args->document, options, title + args->name, [&](ops::ChangeBuilder& b) -> Result<std::string> {
              auto id = ops::find_label(b.document(), args->name);
              if (!id) return id.error();
              if (rename->parsed()) {
                SM_TRY(b.rename_label(*id, args->new_name));
                return "renamed " + args->name + " to " + args->new_name;
              }
              if (recolor->parsed()) {
                auto c = parse_color(args->color);
                if (!c) return c.error();
                SM_TRY(b.recolor_label(*id, *c));
                return "recoloured " + args->name;
              }
              SM_TRY(b.delete_label(*id));
              return "deleted label " + args->name;
            }, kWithoutGeometry);
          }};
}

}  // namespace sm::cli
