#include "format/parent_folders.hpp"

#include <utility>

namespace sm::format {

namespace fs = std::filesystem;

Result<MadeParents> MadeParents::make(const fs::path& path) {
  MadeParents parents;
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = fs::absolute(path, ec).lexically_normal().parent_path(); !p.empty() && !fs::exists(p, ec);
       p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.root_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec)
      return Error(ErrorCode::io, "cannot create the folder " + it->string() + ": " + ec.message(), path.string());
    if (!fs::is_directory(*it, ec))
      return Error(ErrorCode::io, it->string() + " is not a folder", path.string());
    parents.made_.push_back(*it);
  }
  return parents;
}

MadeParents::MadeParents(MadeParents&& other) noexcept : made_(std::exchange(other.made_, {})) {}

MadeParents::~MadeParents() {
  std::error_code ec;
  for (auto it = made_.rbegin(); it != made_.rend(); ++it) fs::remove(*it, ec);  // fails, harmlessly, when not empty
}

}  // namespace sm::format
