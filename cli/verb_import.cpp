// scenemark import MESH -o DOC: a new document over a PLY or OBJ mesh; `import scannet` and
// `import scenenn` read annotated scans (verb_scannet.cpp, verb_scenenn.cpp).
#include <filesystem>

#include "cli/interop_verbs.hpp"
#include "format/document_store.hpp"
#include "format/scene_import.hpp"

namespace sm::cli {

namespace {
struct ImportArgs {
  std::string mesh, output;
  bool force = false;
};
}  // namespace

Verb add_import(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand("import", "Create a document from a mesh (PLY ascii/binary with colours, or OBJ), "
                                               "or from a ScanNet or SceneNN scan (import scannet|scenenn --help)");
  // The mesh form's arguments cannot be required here, or the subcommands could not parse:
  // they are checked when the mesh form runs.
  cmd->add_option("mesh", args->mesh, "Mesh file (.ply or .obj)");
  cmd->add_option("-o,--output", args->output, "Document to create (.smk)");
  cmd->add_flag("-f,--force", args->force, "Replace the document if it exists");
  cmd->require_subcommand(0, 1);
  const std::vector<Verb> forms{add_import_scannet(*cmd, options), add_import_scenenn(*cmd, options)};
  return {cmd, [cmd, forms, args, &options]() -> VerbResult {
            for (const auto& form : forms)
              if (form.command->parsed()) return form.run();
            if (args->mesh.empty() || args->output.empty()) {
              std::fprintf(stderr, "scenemark: error: import needs a MESH and -o DOC (or: import scannet|scenenn …)\n%s",
                           cmd->help().c_str());
              return usage;
            }
            Progress reading(options, "reading " + args->mesh);
            auto scene = format::read_mesh_import(args->mesh);
            if (!scene) return report(scene.error());
            reading.done(scene->summary);
            return create_document(args->output, args->force, options, scene->mesh, scene->title, scene->first_change);
          }};
}

}  // namespace sm::cli
