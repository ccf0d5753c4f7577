// scenemark export ply DOC --color-by … -o OUT: the mesh with colours showing one level;
// `export scannet` and `export scenenn` write annotated scans (verb_scannet.cpp, verb_scenenn.cpp).
#include "cli/frames2d_verbs.hpp"
#include "cli/interop_verbs.hpp"
#include "format/document_store.hpp"
#include "format/mesh_io.hpp"
#include "format/parent_folders.hpp"
#include "ops/vertex_colors.hpp"

namespace sm::cli {

namespace {
struct ExportArgs {
  std::string document, output, color_by = "rgb";
};
}  // namespace

Verb add_export(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand("export", "Write a document out in an interchange format");
  cmd->require_subcommand(1);
  CLI::App* ply = cmd->add_subcommand("ply", "Binary PLY of the mesh, coloured by one level of the document");
  ply->add_option("document", args->document, "Document (.smk)")->required();
  ply->add_option("--color-by", args->color_by, "rgb | supervertex | region | label")
      ->check(CLI::IsMember({"rgb", "supervertex", "region", "label"}));
  ply->add_option("-o,--output", args->output, "PLY file to write")->required();
  const std::vector<Verb> forms{add_export_scannet(*cmd, options), add_export_scenenn(*cmd, options),
                               add_export_masks(*cmd, options)};
  return {cmd, [forms, args, &options]() -> VerbResult {
            for (const auto& form : forms)
              if (form.command->parsed()) return form.run();
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            const auto& doc = store->history().current();
            const auto colors = ops::vertex_colors(doc, *ops::parse_color_by(args->color_by));
            Progress writing(options, "writing " + args->output);
            auto parents = format::MadeParents::make(args->output);  // CLI-14
            if (!parents) return report(parents.error());
            Status written = format::write_ply(args->output, doc.mesh(), colors);
            if (!written) return report(written.error());
            parents->keep();
            writing.done();
            return ok;
          }};
}

}  // namespace sm::cli
