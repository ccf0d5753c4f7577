#pragma once
// Writing a whole folder of files so that it appears complete or not at all: the files go into
// a hidden sibling folder, which is renamed into place once every file is written (the export
// verbs' outputs; the same scheme as scene_folder's). An existing non-empty folder is replaced
// only when `overwrite` is set, and only after the new one is complete.

#include <filesystem>
#include <functional>

#include "model/error.hpp"

namespace sm::format {

Status write_folder_atomically(const std::filesystem::path& dir, bool overwrite,
                               const std::function<Status(const std::filesystem::path& staging)>& write);

}  // namespace sm::format
