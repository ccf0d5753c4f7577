// scenemark import scannet SCENE_DIR -o DOC, scenemark export scannet DOC -o DIR
// (spec/interop.md, IO-1 … IO-29).
#include "cli/interop_verbs.hpp"
#include "format/document_store.hpp"
#include "format/scannet_interop.hpp"
#include "format/scene_import.hpp"

namespace sm::cli {

namespace {

struct ImportArgs {
  std::string folder, output, tsv;
  bool force = false, strict = false, allow_unknown_labels = false;
};

struct ExportArgs {
  std::string document, output, tsv, scene, labels_ply;
  bool force = false;
};

}  // namespace

Verb add_import_scannet(CLI::App& import, const GlobalOptions& options) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = import.add_subcommand("scannet", "Create a document from a ScanNet scan folder (mesh, segs.json, aggregation.json)");
  cmd->add_option("folder", args->folder, "Scan folder holding <scene>_vh_clean_2.ply and its annotation")->required();
  cmd->add_option("-o,--output", args->output, "Document to create (.smk)")->required();
  cmd->add_option("--tsv", args->tsv, "Label table: ScanNet label map v1 or v2, or a plain list (default: built-in table)");
  cmd->add_flag("-f,--force", args->force, "Replace the document if it exists");
  cmd->add_flag("--allow-unknown-labels", args->allow_unknown_labels,
                "Import labels missing from --tsv without class ids (a warning each) instead of failing");
  cmd->add_flag("--strict", args->strict, "Treat every warning as an error");
  return {cmd, [args, &options]() -> VerbResult {
            auto table = read_optional_label_table(args->tsv);
            if (!table) return report(table.error());
            Progress reading(options, "reading " + args->folder);
            auto scene = format::read_scannet_import(args->folder, {*table ? &**table : nullptr, args->allow_unknown_labels});
            if (!scene) return report(scene.error());
            reading.done(scene->summary);
            if (int stop = report_warnings(scene->warnings, args->strict); stop != ok) return stop;
            return create_document(args->output, args->force, options, scene->mesh, scene->title, scene->first_change);
          }};
}

Verb add_export_scannet(CLI::App& exporter, const GlobalOptions& options) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = exporter.add_subcommand("scannet", "ScanNet scan folder: mesh, segs.json, aggregation.json, labels.ply, 2D PNGs");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("-o,--output", args->output, "Folder to create")->required();
  cmd->add_option("--tsv", args->tsv, "Label table for labels without NYU40 / ScanNet ids of their own");
  cmd->add_option("--scene", args->scene, "Scene name for the file names (default: metadata scene_id, else 'scene')");
  cmd->add_option("--labels-ply-ids", args->labels_ply, "Ids in labels.ply: nyu40 | scannet (default: what import found, else nyu40)")
      ->check(CLI::IsMember({"nyu40", "scannet"}));
  cmd->add_flag("-f,--force", args->force, "Replace the folder if it exists");
  return {cmd, [args, &options]() -> VerbResult {
            auto table = read_optional_label_table(args->tsv);
            if (!table) return report(table.error());
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            format::ScannetExportOptions o;
            o.scene = args->scene;
            o.table = *table ? &**table : nullptr;
            o.overwrite = args->force;
            if (!args->labels_ply.empty())
              o.labels_ply = args->labels_ply == "nyu40" ? format::LabelsPlyIds::nyu40 : format::LabelsPlyIds::scannet_id;
            Progress writing(options, "writing " + args->output);
            auto written = format::write_scannet_scene(args->output, store->history().current(), o);
            if (!written) return report(written.error());
            writing.done(written->scene + ": " + std::to_string(written->segments) + " segments, " +
                         std::to_string(written->groups) + " segGroups, " + std::to_string(written->poses) + " poses, " +
                         std::to_string(written->frames) + " frames of 2D labels");
            return report_warnings(written->warnings, false);
          }};
}

}  // namespace sm::cli
