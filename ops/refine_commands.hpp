#pragma once
// The refine verbs (merge, extract, split, label, create label) as one-change commands that every
// front end runs the same way: the CLI's verbs and the Python module's edit session build them
// here, so a change reads the same (title, ops, the line that says what it did) whoever made it.
// spec/python.md PY-1.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ops/label_set.hpp"
#include "ops/stroke.hpp"

namespace sm::ops {

// One command: the title its change is recorded with, and the edit that adds its ops and returns
// the line telling what it did ("merged …, … into …").
struct EditCommand {
  std::string title;
  std::function<Result<std::string>(ChangeBuilder&)> edit;
};

// What merge and label act on: the listed regions (ids, or id texts resolved against the document
// as unique prefixes, CLI-44), else the regions under the stroke.
struct RegionChoice {
  std::vector<RegionId> regions;
  std::optional<Stroke> stroke;
  std::vector<std::string> region_texts;
};

// REF-10 over the chosen regions.
EditCommand merge_command(RegionChoice choice);
// REF-11: the listed supervertices, else those under the stroke.
EditCommand extract_command(std::vector<model::SupervertexIndex> supervertices, std::optional<Stroke> stroke);
// REF-12: the split's ends as supervertices, else the supervertices under the stroke's first and last points.
EditCommand split_command(std::optional<std::pair<model::SupervertexIndex, model::SupervertexIndex>> ends,
                          std::optional<Stroke> stroke, double gamma);
// REF-13: `label` (a name or id) on each chosen region, or no label when `clear`.
EditCommand label_command(RegionChoice choice, std::string label, std::optional<std::string> note, bool clear);
// REF-30: a new label.
EditCommand create_label_command(LabelSpec spec);

}  // namespace sm::ops
