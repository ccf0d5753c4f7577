#include "format/staged_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <random>

#include "format/atomic_file.hpp"

namespace sm::format {

Status write_folder_atomically(const std::filesystem::path& dir, bool overwrite,
                               const std::function<Status(const std::filesystem::path& staging)>& write) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    return Error(ErrorCode::already_exists, dir.string() + " exists and is not a folder");
  if (std::filesystem::exists(dir, ec) && !overwrite && !std::filesystem::is_empty(dir, ec))
    return Error(ErrorCode::already_exists, dir.string() + " exists and is not empty (pass --force to replace it)");
  const auto parent = dir.has_parent_path() ? dir.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent, ec))
    return Error(ErrorCode::io, "cannot create " + dir.string() + ": the folder " + parent.string() + " does not exist");
  std::random_device entropy;
  const auto staging = parent / ("." + dir.filename().string() + ".partial" + std::to_string(entropy() % 1000000));
  if (!std::filesystem::create_directory(staging, ec))
    return Error(ErrorCode::io, "cannot create " + staging.string() + ": " + ec.message());
  // Every file of the staging folder is flushed at once, before the folder takes its place.
  Status written;
  {
    DeferredFlush deferred;
    written = write(staging);
  }
  if (written && !DeferredFlush::active()) written = flush_filesystem(staging);
  if (!written) {
    std::filesystem::remove_all(staging, ec);
    return written;
  }
  const auto old = parent / ("." + dir.filename().string() + ".old" + std::to_string(entropy() % 1000000));
  const bool had_old = std::filesystem::exists(dir, ec);
  if (had_old) std::filesystem::rename(dir, old, ec);
  if (ec) {
    std::filesystem::remove_all(staging, ec);
    return Error(ErrorCode::io, "cannot move " + dir.string() + " aside: " + ec.message());
  }
  std::filesystem::rename(staging, dir, ec);
  if (ec) {
    const std::string problem = ec.message();
    if (had_old) std::filesystem::rename(old, dir, ec);
    std::filesystem::remove_all(staging, ec);
    return Error(ErrorCode::io, "cannot create " + dir.string() + ": " + problem);
  }
  if (had_old) std::filesystem::remove_all(old, ec);
  if (!DeferredFlush::active())
    if (const int dfd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
      ::fsync(dfd);  // makes the rename itself durable
      ::close(dfd);
    }
  return {};
}

}  // namespace sm::format
