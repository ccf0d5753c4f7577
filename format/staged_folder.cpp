#include "format/staged_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <random>
#include <utility>

#include "format/atomic_file.hpp"

namespace sm::format {

namespace fs = std::filesystem;

namespace {

fs::path parent_of(const fs::path& dir) { return dir.has_parent_path() ? dir.parent_path() : fs::path("."); }

fs::path sibling(const fs::path& dir, const char* kind) {
  std::random_device entropy;
  return parent_of(dir) / ("." + dir.filename().string() + kind + std::to_string(entropy() % 1000000));
}

}  // namespace

Result<StagedFolder> StagedFolder::begin(const fs::path& dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    return Error(ErrorCode::already_exists, dir.string() + " exists and is not a folder");
  if (fs::exists(dir, ec) && !overwrite && !fs::is_empty(dir, ec))
    return Error(ErrorCode::already_exists, dir.string() + " exists and is not empty (pass --force to replace it)");
  auto parents = MadeParents::make(dir);  // CLI-14: out/ of -o out/scene is made, and unmade on failure
  if (!parents) return parents.error();
  auto staging = sibling(dir, ".partial");
  if (!fs::create_directory(staging, ec)) return Error(ErrorCode::io, "cannot create " + staging.string() + ": " + ec.message());
  return StagedFolder(dir, std::move(staging), std::move(*parents));
}

StagedFolder::StagedFolder(StagedFolder&& other) noexcept
    : dir_(std::move(other.dir_)),
      staging_(std::move(other.staging_)),
      parents_(std::move(other.parents_)),
      open_(std::exchange(other.open_, false)) {}

StagedFolder::~StagedFolder() {
  std::error_code ec;
  if (open_) fs::remove_all(staging_, ec);
}

Status StagedFolder::commit() {
  if (!open_) return Error(ErrorCode::precondition, "the staging folder of " + dir_.string() + " is already closed");
  const bool flush = !DeferredFlush::active();
  if (flush) SM_TRY(flush_filesystem(staging_));
  std::error_code ec;
  const auto old = sibling(dir_, ".old");
  const bool had_old = fs::exists(dir_, ec);
  if (had_old) fs::rename(dir_, old, ec);
  if (ec) return Error(ErrorCode::io, "cannot move " + dir_.string() + " aside: " + ec.message());
  fs::rename(staging_, dir_, ec);
  if (ec) {
    const std::string problem = ec.message();
    if (had_old) fs::rename(old, dir_, ec);
    return Error(ErrorCode::io, "cannot create " + dir_.string() + ": " + problem);
  }
  open_ = false;
  parents_.keep();
  if (had_old) fs::remove_all(old, ec);
  if (flush)
    if (const int dfd = ::open(parent_of(dir_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
      ::fsync(dfd);  // makes the rename itself durable
      ::close(dfd);
    }
  return {};
}

Status write_folder_atomically(const fs::path& dir, bool overwrite, const std::function<Status(const fs::path& staging)>& write) {
  auto folder = StagedFolder::begin(dir, overwrite);
  if (!folder) return folder.error();
  {
    DeferredFlush deferred;  // every file of the staging folder is flushed at once, by the commit
    SM_TRY(write(folder->staging()));
  }
  return folder->commit();
}

}  // namespace sm::format
