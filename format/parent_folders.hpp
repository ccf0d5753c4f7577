#pragma once
// The folders missing above an output path, made for writing it and removed again (while still
// empty) unless the write succeeded: `export scannet doc -o out/scene0000_00` creates `out/`
// and, when it fails, leaves no empty `out/` behind (spec/cli.md CLI-14).

#include <filesystem>
#include <vector>

#include "model/error.hpp"

namespace sm::format {

class MadeParents {
 public:
  // Makes every missing folder above `path`; the error names the one that cannot be made.
  static Result<MadeParents> make(const std::filesystem::path& path);
  MadeParents(MadeParents&& other) noexcept;
  MadeParents& operator=(MadeParents&&) = delete;
  ~MadeParents();  // removes the folders made, deepest first, unless kept (or no longer empty)

  void keep() { made_.clear(); }

 private:
  MadeParents() = default;
  std::vector<std::filesystem::path> made_;  // outermost first
};

}  // namespace sm::format
