#pragma once
// A label table (format/label_table.hpp) as the label specs ops::import_labels loads (REF-33):
// the table's ScanNet and NYU40 classes; a plain list names labels only. Shared by
// `scenemark labels load` and the app's label panel.

#include <vector>

#include "format/label_table.hpp"
#include "ops/label_set.hpp"

namespace sm::format {

std::vector<ops::LabelSpec> label_specs(const LabelTable& table);

}  // namespace sm::format
