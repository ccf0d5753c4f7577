#pragma once
// `merge --resolutions FILE` (spec/cli.md CLI-102): the JSON a merge printed with --json, each
// conflict given a "choice" of ours, theirs or base. Conflicts without a choice (absent or null)
// are left as they are.

#include <filesystem>
#include <map>
#include <string>

#include "ops/merge.hpp"

namespace sm::format {

// Conflict id → choice. A file that is not such JSON, a conflict without an id, a choice that is
// none of the three, or one conflict chosen twice is an error naming the file and the entry.
Result<std::map<std::string, ops::Choice>> read_merge_resolutions(const std::filesystem::path& path);

}  // namespace sm::format
