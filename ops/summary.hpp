#pragma once
// What `info` and `log` show: plain values computed from a history, for any front end to
// print as text or JSON.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ops/history.hpp"

namespace sm::ops {

struct DocumentSummary {
  std::size_t vertices = 0, faces = 0;
  bool has_colors = false, has_normals = false;
  std::size_t supervertices = 0, regions = 0, labelled_regions = 0;
  std::vector<std::string> labels;  // names, ascending by id
  std::size_t frames = 0, masks = 0;
  std::size_t changes = 0;
  std::string undo_title, redo_title;  // empty: nothing to undo / redo
  std::uint64_t content_hash = 0;
};

DocumentSummary summarize(const History& history);

struct ChangeSummary {
  std::size_t index = 0;
  std::string id, parent;
  std::string author;
  std::int64_t time_ms = 0;
  std::string title;
  std::string gesture;
  std::size_t undoes = 0;                 // how many changes this one undoes (0: ordinary)
  std::map<std::string, std::size_t> ops;  // op name → count
};

ChangeSummary summarize(const Change& change, std::size_t index);

}  // namespace sm::ops
