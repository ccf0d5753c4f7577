// scenemark import scenenn DIR -o DOC, scenemark export scenenn DOC -o DIR
// (spec/interop.md, IO-40 …).
#include "cli/interop_verbs.hpp"
#include "format/document_store.hpp"
#include "format/scenenn_interop.hpp"

namespace sm::cli {

namespace {

struct ImportArgs {
  std::string folder, output, tsv;
  IntrinsicsArgs intrinsics;
  bool force = false, strict = false;
};

struct ExportArgs {
  std::string document, output, scene;
  bool force = false;
};

}  // namespace

Verb add_import_scenenn(CLI::App& import, const GlobalOptions& options) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = import.add_subcommand("scenenn", "Create a document from a SceneNN scene folder (<id>.ply, <id>.xml, trajectory.log)");
  cmd->add_option("folder", args->folder, "Scene folder")->required();
  cmd->add_option("-o,--output", args->output, "Document to create (.smk)")->required();
  cmd->add_option("--tsv", args->tsv, "Label table giving labels their ScanNet ids (default: built-in table)");
  add_intrinsics_options(*cmd, args->intrinsics);
  cmd->add_flag("-f,--force", args->force, "Replace the document if it exists");
  cmd->add_flag("--strict", args->strict, "Treat every warning as an error");
  return {cmd, [args, &options]() -> VerbResult {
            auto table = read_optional_label_table(args->tsv);
            if (!table) return report(table.error());
            std::optional<model::Intrinsics> intrinsics;
            if (args->intrinsics.given()) {
              auto k = read_intrinsics(args->intrinsics);
              if (!k) return report(k.error());
              intrinsics = *k;
            }
            Progress reading(options, "reading " + args->folder);
            auto scene = format::read_scenenn_scene(args->folder, *table ? &**table : nullptr, intrinsics);
            if (!scene) return report(scene.error());
            reading.done(std::to_string(scene->mesh->vertex_count()) + " vertices, " +
                         std::to_string(scene->annotation.regions.size()) + " regions, " +
                         std::to_string(scene->annotation.frames.size()) + " frames");
            if (int stop = report_warnings(scene->warnings, args->strict); stop != ok) return stop;

            return create_document(args->output, args->force, options, scene->mesh, "Import SceneNN " + scene->scene,
                                   [&](ops::ChangeBuilder& b) { return format::record_annotation(b, std::move(scene->annotation)); });
          }};
}

Verb add_export_scenenn(CLI::App& exporter, const GlobalOptions& options) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = exporter.add_subcommand("scenenn", "SceneNN scene folder: labelled <id>.ply, <id>.xml, trajectory.log, 2D labels");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("-o,--output", args->output, "Folder to create")->required();
  cmd->add_option("--scene", args->scene, "Scene id for the file names (default: metadata scene_id, else 'scene')");
  cmd->add_flag("-f,--force", args->force, "Replace the folder if it exists");
  return {cmd, [args, &options]() -> VerbResult {
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            Progress writing(options, "writing " + args->output);
            auto written = format::write_scenenn_scene(args->output, store->history().current(), {args->scene, args->force});
            if (!written) return report(written.error());
            writing.done(written->scene + ": " + std::to_string(written->objects) + " objects, " +
                         std::to_string(written->frames) + " poses, " + std::to_string(written->masks) + " label images");
            return report_warnings(written->warnings, false);
          }};
}

}  // namespace sm::cli
