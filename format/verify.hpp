#pragma once
// `verify`: every check a document on disk can be put to — file checksums and structure,
// invariants of the base and current states, the journal, and replay from the base.

#include <filesystem>
#include <vector>

#include "format/report_json.hpp"

namespace sm::format {

std::vector<VerifyCheck> verify_document(const std::filesystem::path& path);

}  // namespace sm::format
