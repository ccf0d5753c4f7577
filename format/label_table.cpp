#include "format/label_table.hpp"

#include <algorithm>
#include <charconv>

#include "format/atomic_file.hpp"

namespace sm::format {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\r' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_tabs(std::string_view line) {
  std::vector<std::string_view> cells;
  for (std::size_t start = 0;;) {
    const std::size_t tab = line.find('\t', start);
    cells.push_back(trim(line.substr(start, tab == std::string_view::npos ? std::string_view::npos : tab - start)));
    if (tab == std::string_view::npos) return cells;
    start = tab + 1;
  }
}

std::optional<int> parse_int(std::string_view s) {
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

Error bad_line(const std::string& source, std::size_t line, const std::string& what) {
  return Error(ErrorCode::corrupt_data, what, source + ": line " + std::to_string(line));
}

// The lines of `text` with their 1-based numbers; CR LF and LF both end a line.
std::vector<std::pair<std::size_t, std::string_view>> numbered_lines(std::string_view text) {
  std::vector<std::pair<std::size_t, std::string_view>> lines;
  std::size_t number = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.emplace_back(++number, line);
    pos = end + 1;
  }
  return lines;
}

struct Columns {
  std::size_t id = 0, name = 0, nyu40 = 0;
  std::size_t needed() const { return std::max({id, name, nyu40}) + 1; }
};

std::optional<std::size_t> column(const std::vector<std::string_view>& header, std::string_view name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  return std::nullopt;
}

}  // namespace

const char* to_string(LabelTableKind kind) {
  switch (kind) {
    case LabelTableKind::scannet_v1: return "ScanNet v1 label map";
    case LabelTableKind::scannet_v2: return "ScanNet v2 label map";
    case LabelTableKind::plain_list: return "plain label list";
  }
  return "label table";
}

Result<LabelTable> LabelTable::create(LabelTableKind kind, std::vector<LabelTableRow> rows, const std::string& source) {
  LabelTable table;
  table.kind_ = kind;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto [it, fresh] = table.by_name_.emplace(rows[i].name, i);
    if (!fresh)
      return bad_line(source, rows[i].line, "the label '" + rows[i].name + "' is listed again (first on line " +
                                                std::to_string(rows[it->second].line) + "); names must be unique");
  }
  table.rows_ = std::move(rows);
  return table;
}

const LabelTableRow* LabelTable::find(std::string_view name) const {
  const auto it = by_name_.find(std::string(name));
  return it == by_name_.end() ? nullptr : &rows_[it->second];
}

Result<LabelTable> parse_label_table(std::string_view text, const std::string& source) {
  const auto lines = numbered_lines(text);
  std::size_t first = 0;
  while (first < lines.size() && trim(lines[first].second).empty()) ++first;
  if (first == lines.size()) return Error(ErrorCode::corrupt_data, source + ": the label table is empty");

  std::vector<LabelTableRow> rows;
  if (lines[first].second.find('\t') == std::string_view::npos) {
    for (std::size_t i = first; i < lines.size(); ++i) {
      const auto [number, line] = lines[i];
      const std::string_view name = trim(line);
      if (name.empty()) continue;
      if (line.find('\t') != std::string_view::npos)
        return bad_line(source, number, "a plain label list has one name a line, but this line holds a tab");
      rows.push_back({static_cast<int>(rows.size() + 1), std::string(name), std::nullopt, number});
    }
    return LabelTable::create(LabelTableKind::plain_list, std::move(rows), source);
  }

  const auto header = split_tabs(lines[first].second);
  const auto id = column(header, "id");
  const auto nyu40 = column(header, "nyu40id");
  const auto raw = column(header, "raw_category");
  const auto category = column(header, "category");
  if (!id || !nyu40 || !(raw || category))
    return bad_line(source, lines[first].first,
                    "the header names neither a ScanNet v2 label map (id, raw_category, …, nyu40id) nor a v1 one "
                    "(id, category, …, nyu40id)");
  const LabelTableKind kind = raw ? LabelTableKind::scannet_v2 : LabelTableKind::scannet_v1;
  const Columns cols{*id, raw ? *raw : *category, *nyu40};

  for (std::size_t i = first + 1; i < lines.size(); ++i) {
    const auto [number, line] = lines[i];
    if (trim(line).empty()) continue;
    const auto cells = split_tabs(line);
    if (cells.size() < cols.needed())
      return bad_line(source, number, "the row has " + std::to_string(cells.size()) + " columns; its id, name and "
                                      "nyu40id need at least " + std::to_string(cols.needed()));
    LabelTableRow row;
    row.line = number;
    const auto scannet_id = parse_int(cells[cols.id]);
    if (!scannet_id || *scannet_id < 0)
      return bad_line(source, number, "the id '" + std::string(cells[cols.id]) + "' is not a non-negative integer");
    row.scannet_id = *scannet_id;
    row.name = std::string(cells[cols.name]);
    if (row.name.empty()) return bad_line(source, number, "the label name (column " + std::to_string(cols.name + 1) + ") is empty");
    if (!cells[cols.nyu40].empty()) {
      const auto n = parse_int(cells[cols.nyu40]);
      if (!n || *n < 0 || *n > 40)
        return bad_line(source, number, "the nyu40id '" + std::string(cells[cols.nyu40]) + "' is not an NYU40 class 0 … 40");
      row.nyu40_id = *n;
    }
    rows.push_back(std::move(row));
  }
  return LabelTable::create(kind, std::move(rows), source);
}

Result<LabelTable> read_label_table(const std::filesystem::path& path) {
  auto text = read_file(path, std::size_t{64} << 20);
  if (!text) return text.error();
  return parse_label_table(*text, path.string());
}

}  // namespace sm::format
