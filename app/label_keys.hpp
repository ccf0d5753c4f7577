#pragma once
// The label bar's number keys (spec/app.md APP-30 … APP-33): keys 1 … 9 are slots the annotator
// pins labels to, by name, so that a key means the same label whatever else the label set holds
// — after creating labels, after loading a 1132-line ScanNet table, in the next scene of the
// same project. Pins are the user's settings (app state, never history). No wxWidgets here.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/document.hpp"

namespace sm::app {

class LabelKeys {
 public:
  static constexpr int kSlots = 9;

  // The label name pinned to `slot` (1 … 9), empty when none.
  const std::string& pinned(int slot) const;
  // The slot holding `name`, if any.
  std::optional<int> slot_of(const std::string& name) const;
  // Pins `name` to `slot`, moving it off any other slot (a label has at most one key).
  void pin(int slot, const std::string& name);
  void unpin(int slot);
  // APP-31: a label the annotator creates in the app takes the first free slot (none when all
  // nine are taken); returns it. Labels loaded from a table never do: a table of 1132 labels
  // must not fill the keys with ";amps" and "ac unit".
  std::optional<int> pin_to_free_slot(const std::string& name);

  // APP-31: when a document opens with at most nine labels, those without a key take the free
  // ones in alphabetical order, so a small project's labels are keys at once; a larger label set
  // (a ScanNet table) is left for the annotator to pin. Returns whether any pin changed.
  bool adopt_small_label_set(const model::Document& doc);

  // What key `slot` assigns in `doc`: the label of the pinned name, if the document has it.
  std::optional<model::LabelId> label(const model::Document& doc, int slot) const;

  // The pins as nine lines (one name or empty each), and back: how the settings store them.
  std::vector<std::string> to_lines() const;
  static LabelKeys from_lines(const std::vector<std::string>& lines);

 private:
  std::array<std::string, kSlots> names_;
};

// APP-32: the labels whose names contain `needle` (case-insensitive), best match first: exact
// names, then names starting with it, then names with a word starting with it, then the rest;
// alphabetical within each rank. An empty needle lists every label alphabetically.
std::vector<model::LabelId> ranked_labels(const model::Document& doc, const std::string& needle);

}  // namespace sm::app
