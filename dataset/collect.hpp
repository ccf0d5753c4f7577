#pragma once
// `dataset collect`: every task's latest result gathered into WORK/summary.json, with a contact
// sheet of the scenes' renders (WORK/contact_sheet.png), and the tasks to run again
// (spec/dataset.md, DS-22 … DS-24).

#include <filesystem>
#include <vector>

#include "format/dataset_files.hpp"

namespace sm::dataset {

struct CollectReport {
  format::DatasetSummary summary;
  std::vector<std::size_t> failed, missing;  // task indices
  std::filesystem::path summary_file, contact_sheet;
};

Result<CollectReport> collect(const std::filesystem::path& work);

}  // namespace sm::dataset
