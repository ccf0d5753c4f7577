#include "format/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <utility>

namespace sm::format {

std::string describe_file_type(unsigned st_mode) {
  if (S_ISFIFO(st_mode)) return "a FIFO";
  if (S_ISDIR(st_mode)) return "a directory";
  if (S_ISCHR(st_mode)) return "a character device";
  if (S_ISBLK(st_mode)) return "a block device";
  if (S_ISSOCK(st_mode)) return "a socket";
  return "not a regular file";
}

Result<InputFile> InputFile::open(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return Error(ErrorCode::io, "cannot open " + path.string() + ": " + std::strerror(errno));
  InputFile file(fd, 0, path);
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Error(ErrorCode::io, "cannot stat " + path.string() + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    return Error(ErrorCode::io, "cannot read " + path.string() + ": it is " + describe_file_type(st.st_mode) +
                                    ", not a regular file");
  // Regular files never block; clearing the flag keeps later reads ordinary all the same.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  file.size_ = static_cast<std::size_t>(st.st_size);
  return file;
}

InputFile::InputFile(InputFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), size_(other.size_), path_(std::move(other.path_)) {}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
    path_ = std::move(other.path_);
  }
  return *this;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

Status InputFile::read_into(char* out, std::size_t bytes) const {
  std::size_t done = 0;
  while (done < bytes) {
    const ssize_t got = ::pread(fd_, out + done, bytes - done, static_cast<off_t>(done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      const std::string why = got < 0 ? std::strerror(errno) : "the file shrank while it was read";
      return Error(ErrorCode::io, "cannot read " + path_.string() + ": " + why);
    }
    done += static_cast<std::size_t>(got);
  }
  return {};
}

// The filebuf reads through its own duplicate of the descriptor and closes it; the InputFile
// only vouched for what the descriptor is.
struct InputStream::Buffer {
  explicit Buffer(int fd) : filebuf(fd, std::ios::in | std::ios::binary, 1 << 16) {}
  __gnu_cxx::stdio_filebuf<char> filebuf;
};

Result<std::unique_ptr<InputStream>> InputStream::open(const std::filesystem::path& path) {
  auto file = InputFile::open(path);
  if (!file) return file.error();
  const int fd = ::fcntl(file->fd(), F_DUPFD_CLOEXEC, 0);
  if (fd < 0) return Error(ErrorCode::io, "cannot open " + path.string() + ": " + std::strerror(errno));
  return std::unique_ptr<InputStream>(new InputStream(std::make_unique<Buffer>(fd)));
}

InputStream::InputStream(std::unique_ptr<Buffer> buffer) : std::istream(&buffer->filebuf), buffer_(std::move(buffer)) {}

InputStream::~InputStream() = default;

}  // namespace sm::format
