// scenemark: segment and annotate reconstructed 3D indoor scenes (spec/cli.md).
#include <cstdio>
#include <vector>

#include "cli/frames2d_verbs.hpp"
#include "cli/interop_verbs.hpp"
#include "cli/search_verbs.hpp"
#include "model/mesh.hpp"

int main(int argc, char** argv) {
  using namespace sm::cli;
  CLI::App app{"scenemark: segment and annotate reconstructed 3D indoor scenes", "scenemark"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "scenemark 0.1.0");
  GlobalOptions options;
  app.add_option("--author", options.author, "Name recorded with the changes this command makes");
  app.add_flag("-q,--quiet", options.quiet, "No progress messages on stderr");

  std::vector<Verb> verbs{add_import(app, options), add_info(app, options),   add_export(app, options),
                          add_log(app, options),    add_undo(app, options),   add_redo(app, options),
                          add_apply(app, options),  add_replay(app, options), add_verify(app, options),
                          add_save(app, options),   add_render(app, options), add_generate(app, options),
                          add_segment(app, options), add_eval(app, options),   add_regions(app, options),
                          add_merge(app, options),   add_extract(app, options), add_split(app, options),
                          add_label(app, options),   add_labels(app, options),  add_diff(app, options),
                          add_blame(app, options),   add_frames(app, options),
                          add_reconstruct(app, options), add_search(app, options),
                          add_guided_merge(app, options), add_dataset(app, options),
                          add_project(app, options), add_mask(app, options)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? ok : usage;
  }
  for (auto& verb : verbs)
    if (verb.command->parsed()) {
      try {
        return verb.run();
      } catch (const sm::model::MeshLoadError& e) {
        // A verb that opened its document without decoding the mesh (FMT-81) met a damaged mesh
        // section after all: the file's error, as any verb reports it.
        return report(e.error);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "scenemark: internal error: %s\n", e.what());
        return internal_error;
      }
    }
  return usage;
}
