#pragma once
// Label tables: which ScanNet label id and NYU40 class a label name stands for (spec/interop.md,
// IO-30 …). Three forms are read, told apart by the header line:
//   - ScanNet v1 `scannet-labels.combined.tsv`: id, category, count, nyuId, nyu40id, …
//     (the name is `category`);
//   - ScanNet v2 `scannetv2-labels.combined.tsv`: id, raw_category, category, count, nyu40id, …
//     (the name is `raw_category`, the free text of aggregation.json);
//   - a plain list, one label name a line and no tabs: the id is the line's position among the
//     names (1-based, as ScanNet's LabelUtil does without an id column), no NYU40 class.
// Columns are found by their header names, so their order and extra columns do not matter.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "model/error.hpp"

namespace sm::format {

enum class LabelTableKind { scannet_v1, scannet_v2, plain_list };

const char* to_string(LabelTableKind kind);

struct LabelTableRow {
  int scannet_id = 0;             // the `id` column (not unique in v2: rows of one category share it)
  std::string name;               // the unique key: raw_category (v2), category (v1), the line (list)
  std::optional<int> nyu40_id;    // 0 … 40; absent when the cell is empty or the table has none
  std::size_t line = 0;           // 1-based line of the file, for messages
};

class LabelTable {
 public:
  LabelTable() = default;
  // Checks that names are unique; the error names the line of the second occurrence.
  static Result<LabelTable> create(LabelTableKind kind, std::vector<LabelTableRow> rows, const std::string& source);

  LabelTableKind kind() const { return kind_; }
  const std::vector<LabelTableRow>& rows() const { return rows_; }
  // The row of a name, compared exactly (ScanNet's scripts do too).
  const LabelTableRow* find(std::string_view name) const;

 private:
  LabelTableKind kind_ = LabelTableKind::plain_list;
  std::vector<LabelTableRow> rows_;
  std::unordered_map<std::string, std::size_t> by_name_;
};

// Reads a label table. A malformed row (a missing column, an id that is not a non-negative
// integer, an NYU40 id outside 0 … 40, an empty or repeated name) is a corrupt_data error whose
// context is "<file>: line <n>".
Result<LabelTable> read_label_table(const std::filesystem::path& path);
// The same from text already in memory; `source` names it in errors.
Result<LabelTable> parse_label_table(std::string_view text, const std::string& source);

}  // namespace sm::format
