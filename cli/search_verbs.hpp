#pragma once
// The object-search verbs and the options they share (spec/cli.md CLI-70 … CLI-73).

#include <functional>

#include "cli/cli_support.hpp"
#include "ops/object_search.hpp"

namespace sm::cli {

// --samples --sample-seed --shape-threshold --alignment-threshold --delta --dummy-cost --iterations
struct SearchOptions {
  ops::SamplingOptions sampling;
  algo::ObjectSearchOptions search;
  void add_to(CLI::App& cmd);
};

Verb add_search(CLI::App& app, const GlobalOptions& options);
Verb add_guided_merge(CLI::App& app, const GlobalOptions& options);
// `eval search`, under the eval verb; `run` is what it does once parsed.
CLI::App* add_eval_search(CLI::App& eval, const GlobalOptions& options, std::function<VerbResult()>& run);

}  // namespace sm::cli
