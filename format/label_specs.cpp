#include "format/label_specs.hpp"

namespace sm::format {

std::vector<ops::LabelSpec> label_specs(const LabelTable& table) {
  std::vector<ops::LabelSpec> specs;
  const bool classes = table.kind() != LabelTableKind::plain_list;
  specs.reserve(table.rows().size());
  for (const auto& row : table.rows())
    specs.push_back({row.name, std::nullopt, classes ? row.nyu40_id : std::nullopt,
                     classes ? std::optional(row.scannet_id) : std::nullopt, classes});
  return specs;
}

}  // namespace sm::format
