#pragma once
// Where the real scans of ../shared/data are (beside the source tree, as CI lays it out), so
// that tests using them can skip cleanly when they are absent. They are never committed.

#include <cstdlib>
#include <filesystem>

namespace sm::testing {

inline std::filesystem::path shared_data_dir() {
  if (const char* src = std::getenv("SM_SOURCE_DIR")) {
    const auto beside = std::filesystem::path(src) / ".." / "shared" / "data";
    if (std::filesystem::exists(beside)) return beside;
  }
  return "/work/shared/data";
}

}  // namespace sm::testing
