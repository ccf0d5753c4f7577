#pragma once
// merge of whole documents (spec/cli.md CLI-50, CLI-100 … CLI-109): two annotators' work three-way
// with each conflict resolved on its own, a merge in progress continued or aborted, and several
// annotators' work by vote. The region merge's verb, with -o.

#include <string>
#include <vector>

#include "cli/cli_support.hpp"

namespace sm::cli {

struct DocumentMergeArgs {
  std::string output, prefer, resolutions_file, in_progress, strategy = "three-way";
  std::vector<std::string> resolve;  // CONFLICT=ours|theirs|base
  bool force = false, json = false, continue_merge = false, abort_merge = false;
  void add_to(CLI::App& cmd);
  bool wanted() const { return !output.empty() || continue_merge || abort_merge; }
};

// merge [BASE] OURS THEIRS -o OUT, merge --continue DOC, merge --abort DOC,
// merge BASE A B C … -o OUT --strategy vote.
VerbResult merge_documents(const std::vector<std::string>& documents, const DocumentMergeArgs& args,
                           const GlobalOptions& options);

// merge BASE A B … -o OUT --strategy vote (cli/verb_vote.cpp).
VerbResult vote_documents(const std::vector<std::string>& documents, const DocumentMergeArgs& args,
                          const GlobalOptions& options);

// eval agreement A B … (cli/verb_vote.cpp).
Verb add_eval_agreement(CLI::App& eval, const GlobalOptions& options);

}  // namespace sm::cli
