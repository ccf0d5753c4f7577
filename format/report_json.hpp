#pragma once
// JSON renderings of the reports front ends print with --json (one object per call).

#include <string>
#include <vector>

#include "ops/blame.hpp"
#include "ops/diff.hpp"
#include "ops/merge_history.hpp"
#include "ops/region_table.hpp"
#include "ops/search_evaluation.hpp"
#include "ops/summary.hpp"

namespace sm::format {

// The file's own state beside the document's: sizes and what the journal holds.
struct FileState {
  std::string path;
  std::uint64_t file_bytes = 0;
  std::uint64_t journal_bytes = 0;
  std::size_t journaled_changes = 0;
  std::string journal_problem;  // torn tail or unreadable change; empty when clean
};

struct VerifyCheck {
  std::string name;    // "file", "invariants", "journal", "replay"
  bool ok = false;
  std::string detail;
};

std::string to_json(const ops::DocumentSummary& summary, const FileState& file);
std::string to_json(const std::vector<ops::ChangeSummary>& changes);
std::string to_json(const std::vector<VerifyCheck>& checks);
std::string to_json(const std::vector<ops::RegionRow>& regions);
std::string labels_to_json(const model::Document& doc);
std::string to_json(const ops::DocumentDiff& diff, bool verbose);
std::string to_json(const ops::HistoryMerge& merge, const std::string& output);
std::string to_json(const std::vector<ops::BlameLine>& lines);
std::string to_json(const ops::SearchReport& search);
std::string to_json(const ops::SearchEvaluation& evaluation);

}  // namespace sm::format
