#pragma once
// The document's label vocabulary as annotators manage it: create, find, and load whole label
// sets (a ScanNet label TSV or a plain list, read by format/). spec/refine.md REF-30 … REF-34.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "ops/change_builder.hpp"

namespace sm::ops {

struct LabelSpec {
  std::string name;
  std::optional<model::Rgb8> color;  // unset: default_label_color
  std::optional<int> nyu40_id, scannet_id;
  bool has_classes = true;  // false: the spec says nothing of classes (an existing label keeps its own)
};

// REF-31: ScanNet's NYU40 palette colour for a label with an NYU40 class, else a colour of the
// name's hash (stable across documents and annotators).
model::Rgb8 default_label_color(std::string_view name, std::optional<int> nyu40_id);

// REF-30: a label by name, or by its 16-hex-digit id.
Result<LabelId> find_label(const model::Document& doc, std::string_view name_or_id);

Result<LabelId> create_label(ChangeBuilder& b, const LabelSpec& spec);

// REF-32: every spec's label exists afterwards. Missing names are created; an existing name gets
// the spec's classes (when it has them) and colour (when it sets one) where they differ; the rest of the
// document's labels are left alone. Two specs of one name: the first counts, the rest are
// reported in `duplicates`.
struct LabelImport {
  std::size_t created = 0, updated = 0, unchanged = 0;
  std::vector<std::string> duplicates;
};
Result<LabelImport> import_labels(ChangeBuilder& b, std::span<const LabelSpec> specs);

}  // namespace sm::ops
