#include "format/atomic_file.hpp"

#include "format/input_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

namespace sm::format {

namespace {
Error os_error(const std::string& what, const std::filesystem::path& path) {
  return Error(ErrorCode::io, what + " " + path.string() + ": " + std::strerror(errno));
}
}  // namespace

Status write_all(int fd, std::span<const std::byte> bytes, const std::string& what) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error(ErrorCode::io, "cannot write " + what + ": " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  return {};
}

namespace {
thread_local bool flush_deferred = false;
}  // namespace

DeferredFlush::DeferredFlush() : outer_(!flush_deferred) { flush_deferred = true; }
DeferredFlush::~DeferredFlush() {
  if (outer_) flush_deferred = false;
}
bool DeferredFlush::active() { return flush_deferred; }

Status flush_filesystem(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return os_error("cannot open", path);
  const bool flushed = ::syncfs(fd) == 0;
  ::close(fd);
  if (!flushed) return os_error("cannot flush the filesystem of", path);
  return {};
}

Status write_atomically(const std::filesystem::path& target, const std::function<Status(int fd)>& write) {
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::random_device entropy;
  const std::filesystem::path temp =
      dir / ("." + target.filename().string() + ".tmp" + std::to_string(entropy() % 1000000));
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return os_error("cannot create", temp);
  Status status = write(fd);
  const bool flush = !DeferredFlush::active();
  if (status && flush && ::fsync(fd) != 0) status = os_error("cannot flush", temp);
  if (::close(fd) != 0 && status) status = os_error("cannot close", temp);
  if (status && ::rename(temp.c_str(), target.c_str()) != 0) status = os_error("cannot replace", target);
  if (!status) {
    ::unlink(temp.c_str());
    return status;
  }
  if (!flush) return {};
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // makes the rename itself durable
    ::close(dfd);
  }
  return {};
}

Result<std::string> read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  auto file = InputFile::open(path);
  if (!file) return file.error();
  if (file->size() > max_bytes)
    return Error(ErrorCode::unsupported, path.string() + " is larger than " + std::to_string(max_bytes) + " bytes");
  std::string data(file->size(), '\0');
  SM_TRY(file->read_into(data.data(), data.size()));
  return data;
}

}  // namespace sm::format
