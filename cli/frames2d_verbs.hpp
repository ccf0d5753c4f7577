#pragma once
// The 2D segmentation verbs (spec/frames2d.md, spec/cli.md): `project`, `mask paint`,
// `mask overlay`, `export masks` (under export) and `eval oce2d` (under eval).

#include "cli/cli_support.hpp"

namespace sm::cli {

Verb add_project(CLI::App& app, const GlobalOptions& options);
Verb add_mask(CLI::App& app, const GlobalOptions& options);
Verb add_export_masks(CLI::App& exporter, const GlobalOptions& options);
Verb add_eval_oce2d(CLI::App& eval, const GlobalOptions& options);
Verb add_eval_align(CLI::App& eval, const GlobalOptions& options);

}  // namespace sm::cli
