// scenemark merge [BASE] OURS THEIRS -o OUT: three-way merge of two annotators' documents, each
// conflict resolved on its own (--resolve, --resolutions) or all towards one side (--prefer); a
// merge that cannot finish yet kept as a merge in progress (--in-progress), finished with
// --continue or dropped with --abort (spec/cli.md CLI-100 … CLI-106, spec/merge.md MRG-50 …).
#include <chrono>
#include <cstdio>
#include <set>

#include "cli/merge_verbs.hpp"
#include "cli/terminal_text.hpp"
#include "format/document_store.hpp"
#include "format/merge_progress.hpp"
#include "format/merge_resolutions.hpp"
#include "format/report_json.hpp"
#include "format/writer_lock.hpp"

namespace sm::cli {

void DocumentMergeArgs::add_to(CLI::App& cmd) {
  cmd.add_option("-o,--output", output, "Merge documents into this file (spec/merge.md)");
  cmd.add_option("--prefer", prefer, "With -o: resolve every conflict that --resolve does not towards ours or theirs")
      ->check(CLI::IsMember({"ours", "theirs"}));
  cmd.add_option("--resolve", resolve,
                 "With -o or --continue: resolve one conflict, CONFLICT=ours|theirs|base, CONFLICT its id as the conflict "
                 "list prints it (repeatable, or comma-separated)")
      ->delimiter(',')
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd.add_option("--resolutions", resolutions_file,
                 "With -o or --continue: the JSON that --json printed, each conflict given a \"choice\"");
  cmd.add_option("--in-progress", in_progress,
                 "With -o: if conflicts remain, keep the merge in this file (finish it with --continue, drop it with --abort)");
  cmd.add_flag("--continue", continue_merge,
               "Go on with the merge in progress DOCUMENT with the choices given; once no conflict is left, write its output "
               "and remove DOCUMENT");
  cmd.add_flag("--abort", abort_merge, "Drop the merge in progress DOCUMENT (its output is not written)");
  cmd.add_option("--strategy", strategy, "three-way ([BASE] OURS THEIRS) or vote (BASE and two or more annotators)")
      ->check(CLI::IsMember({"three-way", "vote"}));
  cmd.add_flag("--force", force, "With -o: replace OUT (and the --in-progress file) if it exists");
  cmd.add_flag("--json", json, "With -o or --continue: print the outcome and the conflicts as JSON");
}

namespace {

using Choices = std::map<std::string, format::MergeChoice>;

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// CLI-101, CLI-102: the choices given on the command line, signed by who runs it, now.
Result<Choices> given_choices(const DocumentMergeArgs& args, const GlobalOptions& options) {
  const auto meta = change_meta(options, "");
  const std::int64_t when = now_ms();
  Choices out;
  if (!args.resolutions_file.empty()) {
    auto file = format::read_merge_resolutions(args.resolutions_file);
    if (!file) return file.error();
    for (const auto& [id, c] : *file) out[id] = {c, meta.author, when};
  }
  std::set<std::string> seen;
  for (const auto& item : args.resolve) {
    const auto eq = item.find('=');
    const std::string name = item.substr(0, eq), choice_text = eq == std::string::npos ? "" : item.substr(eq + 1);
    const auto choice = ops::parse_choice(choice_text);
    if (eq == std::string::npos || !choice)
      return Error(ErrorCode::invalid_argument, "--resolve " + item + ": expected CONFLICT=ours|theirs|base");
    if (!ops::is_conflict_name(name))
      return Error(ErrorCode::invalid_argument, "--resolve " + item + ": \"" + name +
                                                    "\" is not a conflict id (4 to 16 lower-case hex digits, as the "
                                                    "conflict list prints them)");
    if (!seen.insert(name).second) return Error(ErrorCode::invalid_argument, "--resolve " + name + " is given twice");
    out[name] = {*choice, meta.author, when};  // on the command line: over the file's choice
  }
  return out;
}

struct MergeInputs {
  const ops::History& ours;
  const ops::History& theirs;
  const ops::History* base;
  std::string theirs_name;
  std::optional<ops::Side> prefer;
};

Result<ops::HistoryMerge> run_merge(const MergeInputs& in, const Choices& choices, std::optional<ops::Side> prefer,
                                    const GlobalOptions& options) {
  ops::MergeOptions merge_options;
  merge_options.prefer = prefer;
  ops::ChoiceAuthors authors;
  for (const auto& [name, c] : choices) {
    merge_options.choices[name] = c.choice;
    authors[name] = {c.author, c.time_ms};
  }
  return ops::merge_histories(in.ours, in.theirs, in.base, merge_options, change_meta(options, "Merge " + in.theirs_name),
                              authors);
}

// MRG-53: a choice that names no conflict is a typo — unless it names one that the merge without
// choices lists (another choice made it go away) or that an earlier run listed.
Status check_unmatched(const MergeInputs& in, const ops::HistoryMerge& m, const std::vector<ops::Conflict>& listed_before,
                       const GlobalOptions& options) {
  if (m.merge.unmatched_choices.empty()) return {};
  std::vector<ops::Conflict> listed = listed_before;
  auto plain = run_merge(in, {}, std::nullopt, options);
  if (!plain) return plain.error();
  listed.insert(listed.end(), plain->merge.conflicts.begin(), plain->merge.conflicts.end());
  for (const auto& name : m.merge.unmatched_choices) {
    const bool known = std::any_of(listed.begin(), listed.end(), [&](const ops::Conflict& c) { return c.id.starts_with(name); });
    if (!known)
      return Error(ErrorCode::invalid_argument, "--resolve " + name + ": no conflict of this merge has this id (see the ids "
                                                                      "the conflict list prints)");
  }
  return {};
}

void print_conflicts(const std::vector<ops::Conflict>& conflicts) {
  for (const auto& c : conflicts) {
    std::string chosen;
    if (c.choice) chosen = std::string("  -> ") + ops::choice_name(*c.choice) + (c.by_prefer ? " (--prefer)" : "");
    std::printf("CONFLICT %s (%s) %s: base %s, ours %s, theirs %s%s\n", ops::short_conflict_id(conflicts, c.id).c_str(),
                c.kind.c_str(), terminal_text(c.entity).c_str(), terminal_text(c.base).c_str(),
                terminal_text(c.ours).c_str(), terminal_text(c.theirs).c_str(), chosen.c_str());
  }
}

// The merge is whole: write OUT (CLI-100: the resolutions are in its merge change).
VerbResult write_merged(ops::HistoryMerge& merged, const std::string& output, const std::string& prefer, bool force,
                        bool json) {
  auto written = format::DocumentStore::create(output, std::move(*merged.history), force);
  if (!written) return report(written.error());
  if (json) {
    std::printf("%s\n", format::to_json(merged, output).c_str());
    return ok;
  }
  print_conflicts(merged.merge.conflicts);
  const auto& m = merged.merge;
  std::string resolved;
  if (m.resolved) {
    std::size_t by_prefer = 0;
    for (const auto& c : m.conflicts) by_prefer += c.by_prefer;
    resolved = ", " + std::to_string(m.conflicts.size()) + " conflicts resolved";
    if (by_prefer == m.conflicts.size()) resolved += " for " + prefer;
    else if (by_prefer > 0) resolved += " (" + std::to_string(by_prefer) + " for " + prefer + ")";
  }
  std::printf("%s: %zu changes from ours, %zu from theirs; %zu entities from ours, %zu from theirs%s -> %s\n",
              merged.up_to_date ? "up to date" : "merged", merged.ours_changes, merged.theirs_changes, m.from_ours,
              m.from_theirs, resolved.c_str(), output.c_str());
  return ok;
}

// FMT-100: what a merge in progress keeps. The merged state so far has ours where unresolved.
Status keep_in_progress(const std::filesystem::path& path, format::MergeProgress& progress, const MergeInputs& in,
                        const GlobalOptions& options) {
  auto so_far = run_merge(in, progress.choices, progress.prefer.value_or(ops::Side::ours), options);
  if (so_far && so_far->history) progress.merged_so_far = std::move(*so_far->history);
  return format::save_merge_progress(path, progress);
}

VerbResult report_unresolved(const ops::HistoryMerge& merged, const std::string& output, const std::string& in_progress,
                             bool json) {
  const auto& m = merged.merge;
  if (json) {
    std::printf("%s\n", format::to_json(merged, output).c_str());
  } else {
    print_conflicts(m.conflicts);
    std::printf("%zu conflicts, %zu unresolved: nothing written (resolve each with --resolve CONFLICT=ours|theirs|base, "
                "or all with --prefer ours|theirs)\n",
                m.conflicts.size(), m.unresolved);
    if (!in_progress.empty())
      std::printf("merge in progress kept in %s: go on with `scenemark merge --continue %s --resolve CONFLICT=…`, or drop "
                  "it with --abort\n",
                  in_progress.c_str(), in_progress.c_str());
  }
  std::fprintf(stderr, "scenemark: error: %zu unresolved conflicts; %s not written\n", m.unresolved, output.c_str());
  return conflict;
}

std::optional<ops::Side> side_named(const std::string& prefer) {
  if (prefer == "ours") return ops::Side::ours;
  if (prefer == "theirs") return ops::Side::theirs;
  return std::nullopt;
}

VerbResult start_merge(const std::vector<std::string>& documents, const DocumentMergeArgs& args, const GlobalOptions& options) {
  if (documents.size() != 2 && documents.size() != 3)
    return report(Error(ErrorCode::invalid_argument, "merge -o takes OURS THEIRS or BASE OURS THEIRS"));
  if (!args.in_progress.empty() && std::filesystem::exists(args.in_progress) && !args.force)
    return report(Error(ErrorCode::already_exists, args.in_progress + " exists (--force replaces it)"));
  if (!args.in_progress.empty() && std::filesystem::exists(args.in_progress) && !format::is_merge_progress(args.in_progress))
    return report(Error(ErrorCode::invalid_argument, args.in_progress + " is not a merge in progress: not replaced"));
  auto choices = given_choices(args, options);
  if (!choices) return report(choices.error());
  auto opened = open_documents(documents);
  if (!opened) return report(opened.error());
  std::vector<format::DocumentStore>& stores = *opened;
  const bool with_base = documents.size() == 3;
  const MergeInputs in{stores[with_base ? 1 : 0].history(), stores[with_base ? 2 : 1].history(),
                       with_base ? &stores[0].history() : nullptr, documents.back(), side_named(args.prefer)};
  auto merged = run_merge(in, *choices, in.prefer, options);
  if (!merged) return report(merged.error());
  if (Status known = check_unmatched(in, *merged, {}, options); !known) return report(known.error());
  if (merged->history) return write_merged(*merged, args.output, args.prefer, args.force, args.json);
  if (!args.in_progress.empty()) {
    format::MergeProgress progress;
    progress.output = args.output;
    progress.theirs_name = in.theirs_name;
    progress.prefer = in.prefer;
    progress.started_by = change_meta(options, "").author;
    progress.started_ms = now_ms();
    progress.choices = *choices;
    progress.conflicts = merged->merge.conflicts;
    progress.ours = in.ours;
    progress.theirs = in.theirs;
    if (with_base) progress.base = *in.base;
    if (Status kept = keep_in_progress(args.in_progress, progress, in, options); !kept) return report(kept.error());
  }
  return report_unresolved(*merged, args.output, args.in_progress, args.json);
}

// CLI-104: --continue DOC [--resolve …] [-o OUT]: the choices so far and the new ones; whole, the
// merge is written and DOC removed; else DOC keeps every choice made (written atomically, so a
// kill at any moment loses none that an earlier run recorded).
VerbResult continue_merge(const std::string& path, const DocumentMergeArgs& args, const GlobalOptions& options) {
  // FMT-105: one --continue or --abort at a time, so no run's choices replace another's.
  auto lock = format::WriterLock::take(path);
  if (!lock) return report(lock.error());
  auto progress = format::load_merge_progress(path);
  if (!progress) {
    lock->abandon();
    return report(progress.error());
  }
  auto choices = given_choices(args, options);
  if (!choices) return report(choices.error());
  if (!args.prefer.empty()) progress->prefer = side_named(args.prefer);
  if (!args.output.empty()) progress->output = args.output;
  const MergeInputs in{*progress->ours, *progress->theirs, progress->base ? &*progress->base : nullptr,
                       progress->theirs_name, progress->prefer};
  for (auto& [name, c] : *choices) progress->choices[name] = c;
  auto merged = run_merge(in, progress->choices, progress->prefer, options);
  if (!merged) return report(merged.error());
  if (Status known = check_unmatched(in, *merged, progress->conflicts, options); !known) return report(known.error());
  if (merged->history) {
    const std::string prefer = progress->prefer ? ops::choice_name(ops::choice_of(*progress->prefer)) : "";
    const VerbResult written = write_merged(*merged, progress->output, prefer, args.force, args.json);
    if (written != ok) return written;
    std::error_code ec;
    std::filesystem::remove(path, ec);
    if (ec) std::fprintf(stderr, "scenemark: warning: cannot remove %s: %s\n", path.c_str(), ec.message().c_str());
    else lock->remove_with_file();
    return ok;
  }
  progress->conflicts = merged->merge.conflicts;
  if (Status kept = keep_in_progress(path, *progress, in, options); !kept) return report(kept.error());
  return report_unresolved(*merged, progress->output, path, args.json);
}

VerbResult abort_merge(const std::string& path) {
  auto lock = format::WriterLock::take(path);  // FMT-105: not while a --continue runs
  if (!lock) return report(lock.error());
  if (!format::is_merge_progress(path)) {
    lock->abandon();
    return report(Error(ErrorCode::invalid_argument, path + " is not a merge in progress: nothing dropped"));
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);
  if (ec) return report(Error(ErrorCode::io, "cannot remove " + path + ": " + ec.message()));
  lock->remove_with_file();
  std::printf("merge in progress %s dropped\n", path.c_str());
  return ok;
}

}  // namespace

VerbResult merge_documents(const std::vector<std::string>& documents, const DocumentMergeArgs& args,
                           const GlobalOptions& options) {
  if (args.continue_merge && args.abort_merge) return report(Error(ErrorCode::invalid_argument, "--continue or --abort, not both"));
  if (args.continue_merge || args.abort_merge) {
    if (documents.size() != 1)
      return report(Error(ErrorCode::invalid_argument, "merge --continue and --abort take one merge in progress"));
    return args.abort_merge ? abort_merge(documents[0]) : continue_merge(documents[0], args, options);
  }
  if (args.strategy == "vote") return vote_documents(documents, args, options);
  return start_merge(documents, args, options);
}

}  // namespace sm::cli
