#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "format/atomic_file.hpp"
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
