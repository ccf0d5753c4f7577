#include <doctest/doctest.h>

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "format/atomic_file.hpp"
#include "format/buffered_writer.hpp"
#include "format/staged_folder.hpp"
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

namespace {
std::size_t entries(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}
}  // namespace

TEST_CASE("FMT-20: a staged folder appears only at its commit, replaces the old one whole, and leaves nothing when abandoned") {
  testing::TempDir dir;
  const auto target = dir.path() / "scene";
  std::filesystem::create_directories(target);
  std::ofstream(target / "old.txt") << "old";
  {
    auto abandoned = format::StagedFolder::begin(target, true);
    REQUIRE_MESSAGE(abandoned, abandoned.error().what());
    std::ofstream(abandoned->staging() / "new.txt") << "half";
    CHECK(entries(dir.path()) == 2);  // the folder and its staging sibling
  }
  CHECK(entries(dir.path()) == 1);
  CHECK(*format::read_file(target / "old.txt") == "old");

  auto staged = format::StagedFolder::begin(target, true);
  REQUIRE_MESSAGE(staged, staged.error().what());
  // Moved to another owner before its commit, as a dataset task hands its folder to the thread
  // that commits it: the staging folder is the moved-to object's, and lives on.
  format::StagedFolder moved = std::move(*staged);
  CHECK(std::filesystem::exists(moved.staging()));
  std::ofstream(moved.staging() / "new.txt") << "new";
  CHECK_FALSE(std::filesystem::exists(target / "new.txt"));  // not before the commit
  auto committed = moved.commit();
  REQUIRE_MESSAGE(committed, committed.error().what());
  CHECK(*format::read_file(target / "new.txt") == "new");
  CHECK_FALSE(std::filesystem::exists(target / "old.txt"));  // replaced whole
  CHECK(entries(dir.path()) == 1);  // neither staging nor the old folder left beside it
  CHECK_FALSE(moved.commit());      // once

  auto refused = format::StagedFolder::begin(target, false);
  REQUIRE_FALSE(refused);
  CHECK(refused.error().what().find("not empty") != std::string::npos);
}

TEST_CASE("FMT-20: a buffered writer writes its rows in order across buffer flushes, and its first failed write is the error") {
  testing::TempDir dir;
  const auto path = dir.path() / "rows.bin";
  std::string expected;
  {
    const int fd = ::open(path.c_str(), O_CREAT | O_WRONLY | O_TRUNC, 0644);
    REQUIRE(fd >= 0);
    format::BufferedWriter out(fd, path.string());
    out.append(std::as_bytes(std::span("head", 4)));
    expected = "head";
    // 13-byte rows: the buffer fills mid-row many times over (3 × its size in all).
    for (std::size_t i = 0; i < 3 * format::BufferedWriter::kCapacity / 13; ++i) {
      std::byte* row = out.next(13);
      for (int k = 0; k < 13; ++k) row[k] = static_cast<std::byte>('a' + (i + static_cast<std::size_t>(k)) % 26);
      for (int k = 0; k < 13; ++k) expected += static_cast<char>('a' + (i + static_cast<std::size_t>(k)) % 26);
    }
    const std::string big(2 * format::BufferedWriter::kCapacity + 7, 'z');  // longer than the buffer
    out.append(std::as_bytes(std::span(big)));
    expected += big;
    CHECK(out.finish().ok());
    ::close(fd);
  }
  CHECK(*format::read_file(path) == expected);

  const int full = ::open("/dev/full", O_WRONLY);
  if (full < 0) return;  // no /dev/full here
  format::BufferedWriter out(full, "the test's file");
  for (int i = 0; i < 100'000; ++i) out.next(16);  // rows after the failure go nowhere, harmlessly
  const Status failed = out.finish();
  REQUIRE_FALSE(failed.ok());
  CHECK(failed.error().what().find("the test's file") != std::string::npos);
  ::close(full);
}
