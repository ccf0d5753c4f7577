#pragma once
// Writing a whole folder of files so that it appears complete or not at all: the files go into
// a hidden sibling folder, which is renamed into place once every file is written (the export
// verbs' outputs; the same scheme as scene_folder's). An existing non-empty folder is replaced
// only when `overwrite` is set, and only after the new one is complete.

#include <filesystem>
#include <functional>

#include "format/parent_folders.hpp"
#include "model/error.hpp"

namespace sm::format {

// The staging folder of one such write, open between its files and its commit. The two halves
// can run on different threads: a dataset worker computes its next task while the last one's
// files reach the disk (spec/dataset.md DS-16).
class StagedFolder {
 public:
  // Checks that `dir` may be (re)placed and makes its staging folder, and the folders missing
  // above it (removed again unless the commit succeeds).
  static Result<StagedFolder> begin(const std::filesystem::path& dir, bool overwrite);
  StagedFolder(StagedFolder&& other) noexcept;
  StagedFolder& operator=(StagedFolder&&) = delete;
  ~StagedFolder();  // a staging folder never committed is removed

  // Where the files go. Files written here inside a DeferredFlush leave their flushing to commit().
  const std::filesystem::path& staging() const { return staging_; }
  // Makes every file durable (one syncfs, unless an enclosing DeferredFlush will), then moves
  // the folder into place, the old one aside first and removed after.
  Status commit();

 private:
  StagedFolder(std::filesystem::path dir, std::filesystem::path staging, MadeParents parents)
      : dir_(std::move(dir)), staging_(std::move(staging)), parents_(std::move(parents)) {}
  std::filesystem::path dir_, staging_;
  MadeParents parents_;  // unmade after the destructor's body has removed the staging folder
  bool open_ = true;
};

Status write_folder_atomically(const std::filesystem::path& dir, bool overwrite,
                               const std::function<Status(const std::filesystem::path& staging)>& write);

}  // namespace sm::format
