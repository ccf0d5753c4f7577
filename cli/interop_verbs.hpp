#pragma once
// The interchange verbs (spec/cli.md, spec/interop.md): `import scannet|scenenn`,
// `export scannet|scenenn`, `frames add`. Import and export register their subcommands under
// the `import` and `export` verbs.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "format/label_table.hpp"
#include "model/frame.hpp"

namespace sm::cli {

Verb add_import_scannet(CLI::App& import, const GlobalOptions& options);
Verb add_import_scenenn(CLI::App& import, const GlobalOptions& options);
Verb add_export_scannet(CLI::App& exporter, const GlobalOptions& options);
Verb add_export_scenenn(CLI::App& exporter, const GlobalOptions& options);
Verb add_frames(CLI::App& app, const GlobalOptions& options);
Verb add_reconstruct(CLI::App& app, const GlobalOptions& options);  // cli/verb_reconstruct.cpp

// Prints each warning as "scenemark: warning: …" on stderr (even with --quiet: a warning is
// about the data, not progress). With `strict`, any warning is an error: returns the exit code
// to stop with, else ok.
int report_warnings(const std::vector<std::string>& warnings, bool strict);

// The label table of --tsv (none when `path` is empty), or the error that stops the verb.
Result<std::optional<format::LabelTable>> read_optional_label_table(const std::string& path);

// Camera intrinsics from --intrinsics FILE and/or --fx --fy --cx --cy --width --height.
struct IntrinsicsArgs {
  std::string file;
  std::optional<double> fx, fy, cx, cy;
  std::optional<std::uint32_t> width, height;
  bool given() const { return !file.empty() || fx || fy || cx || cy || width || height; }
};
void add_intrinsics_options(CLI::App& cmd, IntrinsicsArgs& args);
Result<model::Intrinsics> read_intrinsics(const IntrinsicsArgs& args);

// --image-root DIR: the folder frames' image paths are relative to (IO-56); by default the
// document's folder.
void add_image_root_option(CLI::App& cmd, std::string& image_root);
std::filesystem::path image_root(const std::string& image_root_option, const std::string& document);

}  // namespace sm::cli
