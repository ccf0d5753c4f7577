#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "format/atomic_file.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

TEST_CASE("FMT-20: an atomic write replaces the target only when the writer succeeds") {
  testing::TempDir dir;
  const auto target = dir.path() / "doc.bin";
  {
    std::ofstream(target) << "old";
  }
  Status failed = format::write_atomically(target, [](int fd) -> Status {
    SM_TRY(format::write_all(fd, std::as_bytes(std::span("partial", 7)), "test"));
    return Error(ErrorCode::io, "disk full (simulated)");
  });
  CHECK_FALSE(failed.ok());
  CHECK(*format::read_file(target) == "old");
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 1);  // no temporary left

  Status ok = format::write_atomically(target, [](int fd) {
    return format::write_all(fd, std::as_bytes(std::span("new", 3)), "test");
  });
  CHECK(ok.ok());
  CHECK(*format::read_file(target) == "new");
}

TEST_CASE("reading a missing file names the path") {
  auto r = format::read_file("/nonexistent/dir/file.smk");
  REQUIRE_FALSE(r);
  CHECK(r.error().message.find("/nonexistent/dir/file.smk") != std::string::npos);
}
