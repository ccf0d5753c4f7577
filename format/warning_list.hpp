#pragma once
// Warnings of an importer or exporter, each naming the file and the entry. A broken file can
// repeat one finding thousands of times: each kind is listed for its first kMaxPerKind
// occurrences, then counted ("… and 812 more like it"). Also how the interchange messages
// quote names and files.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace sm::format {

inline std::string in_quotes(const std::string& s) { return "'" + s + "'"; }
// How messages name a file: as the user gave its folder.
inline std::string shown(const std::filesystem::path& p) { return p.string(); }

class WarningList {
 public:
  static constexpr std::size_t kMaxPerKind = 10;

  void add(const std::string& kind, std::string text) {
    if (++counts_[kind] <= kMaxPerKind) lines_.push_back(std::move(text));
  }
  void add_all(const std::vector<std::string>& texts) {
    for (const auto& t : texts) lines_.push_back(t);
  }
  // The warnings, with one closing line per kind that went over the limit.
  std::vector<std::string> take() {
    for (const auto& [kind, n] : counts_)
      if (n > kMaxPerKind) lines_.push_back("… and " + std::to_string(n - kMaxPerKind) + " more warnings like it: " + kind);
    counts_.clear();
    return std::move(lines_);
  }

 private:
  std::map<std::string, std::size_t> counts_;
  std::vector<std::string> lines_;
};

}  // namespace sm::format
