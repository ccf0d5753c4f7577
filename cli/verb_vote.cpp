// scenemark merge BASE A B C … -o OUT --strategy vote, and eval agreement A B …: several
// annotators' work combined by vote and their agreement measured (spec/cli.md CLI-107, CLI-108;
// spec/merge.md MRG-60 … MRG-73).
#include <chrono>
#include <cstdio>

#include "cli/merge_verbs.hpp"
#include "cli/terminal_text.hpp"
#include "format/document_store.hpp"
#include "format/vote_json.hpp"

namespace sm::cli {

namespace {

// --resolve TIE=N|base: N the annotator's position among A B C … (1-based).
Result<std::pair<ops::VoteOptions, ops::ChoiceAuthors>> vote_choices(const DocumentMergeArgs& args, std::size_t annotators,
                                                                     const GlobalOptions& options) {
  ops::VoteOptions out;
  ops::ChoiceAuthors authors;
  const auto meta = change_meta(options, "");
  const auto when = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  if (args.prefer == "theirs")
    return Error(ErrorCode::invalid_argument, "with --strategy vote, --prefer ours takes the first annotator's value in every "
                                              "tie; there is no single \"theirs\"");
  if (args.prefer == "ours") out.prefer = 0;
  if (!args.resolutions_file.empty() || !args.in_progress.empty())
    return Error(ErrorCode::invalid_argument, "with --strategy vote, resolve ties with --resolve TIE=N|base "
                                              "(--resolutions and --in-progress are for three-way merges)");
  for (const auto& item : args.resolve) {
    const auto eq = item.find('=');
    const std::string name = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (!ops::is_conflict_name(name))
      return Error(ErrorCode::invalid_argument, "--resolve " + item + ": \"" + name + "\" is not a conflict id");
    ops::VoteChoice c;
    if (value == "base") {
      c.base = true;
    } else {
      std::size_t k = 0;
      try {
        std::size_t used = 0;
        k = std::stoul(value, &used);
        if (used != value.size()) k = 0;
      } catch (const std::exception&) {
        k = 0;
      }
      if (k < 1 || k > annotators)
        return Error(ErrorCode::invalid_argument, "--resolve " + item + ": expected TIE=N (an annotator, 1 to " +
                                                      std::to_string(annotators) + ") or TIE=base");
      c.annotator = k - 1;
    }
    if (!out.choices.emplace(name, c).second) return Error(ErrorCode::invalid_argument, "--resolve " + name + " is given twice");
    authors[name] = {meta.author, when};
  }
  return std::pair(std::move(out), std::move(authors));
}

}  // namespace

VerbResult vote_documents(const std::vector<std::string>& documents, const DocumentMergeArgs& args,
                          const GlobalOptions& options) {
  if (documents.size() < 3)
    return report(Error(ErrorCode::invalid_argument, "merge --strategy vote takes BASE and two or more annotators: BASE A B …"));
  auto choices = vote_choices(args, documents.size() - 1, options);
  if (!choices) return report(choices.error());
  auto opened = open_documents(documents);
  if (!opened) return report(opened.error());
  std::vector<format::DocumentStore>& stores = *opened;
  std::vector<const ops::History*> annotators;
  for (std::size_t k = 1; k < stores.size(); ++k) annotators.push_back(&stores[k].history());
  auto voted = ops::vote_histories(stores[0].history(), annotators, choices->first,
                                   change_meta(options, "Vote of " + std::to_string(annotators.size()) + " annotators"),
                                   choices->second);
  if (!voted) return report(voted.error());
  for (const auto& name : voted->vote.unmatched_choices)
    std::fprintf(stderr, "scenemark: warning: --resolve %s matched no tie of this vote\n", name.c_str());
  if (voted->history) {
    auto written = format::DocumentStore::create(args.output, std::move(*voted->history), args.force);
    if (!written) return report(written.error());
  }
  if (args.json) {
    std::printf("%s\n", format::to_json(*voted, args.output).c_str());
  } else {
    for (const auto& t : voted->vote.ties) {
      std::printf("CONFLICT %s (%s) %s: base %s", t.id.substr(0, 8).c_str(), t.kind.c_str(), t.entity.c_str(),
                  terminal_text(t.base).c_str());
      for (std::size_t k = 0; k < t.values.size(); ++k) std::printf(", %zu %s", k + 1, terminal_text(t.values[k]).c_str());
      std::printf("%s\n", t.choice ? ("  -> " + ops::vote_choice_name(*t.choice)).c_str() : "");
    }
    if (voted->history) {
      const std::size_t n = annotators.size();
      std::vector<std::size_t> by(n + 1, 0);
      for (const auto& a : voted->vote.agreement) ++by[std::min(a.agreed, n)];
      std::printf("voted: %zu annotators, %zu regions; agreed by", n, voted->vote.agreement.size());
      for (std::size_t k = n + 1; k-- > 0;) std::printf(" %zu: %zu%s", k, by[k], k ? "," : "");
      std::printf(" -> %s\n", args.output.c_str());
    } else {
      std::printf("%zu ties, %zu unresolved: nothing written (resolve each with --resolve TIE=N|base, N the annotator)\n",
                  voted->vote.ties.size(), voted->vote.unresolved);
    }
  }
  if (!voted->history) {
    std::fprintf(stderr, "scenemark: error: %zu unresolved ties; %s not written\n", voted->vote.unresolved, args.output.c_str());
    return conflict;
  }
  return ok;
}

Verb add_eval_agreement(CLI::App& eval, const GlobalOptions&) {
  auto documents = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = eval.add_subcommand("agreement", "Inter-annotator agreement: pairwise OCE, per-class agreement, Fleiss' kappa");
  cmd->add_option("documents", *documents, "Two or more annotators' documents over one mesh and segmentation")
      ->required()
      ->expected(2, 1 << 20);
  cmd->add_flag("--json", *json, "Print one JSON object");
  return {cmd, [documents, json]() -> VerbResult {
            auto stores = open_documents(*documents);
            if (!stores) return report(stores.error());
            std::vector<const model::Document*> docs;
            for (const auto& s : *stores) docs.push_back(&s.history().current());
            auto r = ops::agreement(docs);
            if (!r) return report(r.error());
            if (*json) {
              std::printf("%s\n", format::to_json(*r, *documents).c_str());
              return ok;
            }
            for (const auto& p : r->pairs)
              std::printf("OCE %.4f  %s  %s\n", p.oce, (*documents)[p.a].c_str(), (*documents)[p.b].c_str());
            std::printf("mean OCE %.4f over %zu pairs\n", r->mean_oce, r->pairs.size());
            for (const auto& c : r->classes)
              std::printf("class %-20s agreement %.4f (%zu of %zu annotators used it)\n", terminal_text(c.label).c_str(),
                          c.agreement, c.annotators, documents->size());
            if (r->fleiss_kappa)
              std::printf("Fleiss' kappa %.4f over %zu labelled supervertices (observed %.4f, chance %.4f)\n", *r->fleiss_kappa,
                          r->items, r->observed, r->expected);
            else
              std::printf("Fleiss' kappa undefined (%zu labelled supervertices, chance agreement %.4f)\n", r->items, r->expected);
            return ok;
          }};
}

}  // namespace sm::cli
