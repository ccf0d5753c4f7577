#include "ops/author.hpp"

#include <pwd.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

namespace sm::ops {

namespace {

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && (s[start] == ' ' || s[start] == '\t')) ++start;
  return s.substr(start);
}

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value ? trimmed(value) : std::string();
}

std::string lowered(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// `user.name` as the config file at `path` sets it (empty: it does not, or there is no file);
// nullopt for what this reader does not follow: an include, a quoted, escaped or continued value.
std::optional<std::string> user_name_in(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line, section, name;
  while (std::getline(in, line)) {
    std::string text = trimmed(line);
    if (text.empty() || text[0] == '#' || text[0] == ';') continue;
    if (text[0] == '[') {
      const auto close = text.find(']');
      if (close == std::string::npos) return std::nullopt;
      section = lowered(trimmed(text.substr(1, close - 1)));
      if (section.starts_with("include")) return std::nullopt;
      text = trimmed(text.substr(close + 1));  // `[user] name = …` on one line
      if (text.empty() || text[0] == '#' || text[0] == ';') continue;
    }
    if (section != "user") continue;
    const auto equals = text.find('=');
    if (lowered(trimmed(text.substr(0, equals))) != "name") continue;
    if (equals == std::string::npos) return std::nullopt;  // a bare key: git's "true"
    std::string value = text.substr(equals + 1);
    if (value.find_first_of("\"\\") != std::string::npos) return std::nullopt;
    value = trimmed(value.substr(0, value.find_first_of("#;")));
    name = value;
  }
  return name;
}

// `git config user.name` read from git's own files in the common case, without starting git and
// a shell for every editing verb (20–50 ms each, spec/format.md "Whole-process speed"): the
// system file, the global ones (XDG, then ~/.gitconfig) and the repository's around the working
// directory, the last setting winning as in git. nullopt (ask git) when anything moves or adds
// files: a GIT_* variable, a `.git` file (worktrees, submodules), an include.
std::optional<std::string> git_user_name_from_files() {
  for (const char* moved : {"GIT_DIR", "GIT_CONFIG", "GIT_CONFIG_GLOBAL", "GIT_CONFIG_SYSTEM", "GIT_CONFIG_NOSYSTEM",
                            "GIT_CONFIG_COUNT", "GIT_CONFIG_PARAMETERS", "GIT_COMMON_DIR", "GIT_WORK_TREE",
                            "GIT_CEILING_DIRECTORIES", "GIT_DISCOVERY_ACROSS_FILESYSTEM"})
    if (std::getenv(moved)) return std::nullopt;
  namespace fs = std::filesystem;
  std::vector<fs::path> files{"/etc/gitconfig"};
  const std::string home = environment("HOME"), xdg = environment("XDG_CONFIG_HOME");
  if (!xdg.empty()) files.push_back(fs::path(xdg) / "git/config");
  else if (!home.empty()) files.push_back(fs::path(home) / ".config/git/config");
  if (!home.empty()) files.push_back(fs::path(home) / ".gitconfig");
  std::error_code ec;
  for (fs::path dir = fs::current_path(ec); !ec && !dir.empty(); dir = dir.parent_path()) {
    const fs::path dot_git = dir / ".git";
    const auto status = fs::symlink_status(dot_git, ec);
    if (fs::is_directory(status)) {
      files.push_back(dot_git / "config");
      break;
    }
    if (fs::exists(status)) return std::nullopt;  // a worktree's or submodule's `.git` file
    if (fs::exists(dir / "HEAD", ec) && fs::is_directory(dir / "objects", ec)) return std::nullopt;  // bare
    if (dir == dir.parent_path()) break;
  }
  std::string name;
  for (const auto& file : files) {
    auto set = user_name_in(file);
    if (!set) return std::nullopt;
    if (!set->empty()) name = *set;
  }
  return name;
}

// The name git records for this user; empty when git is missing or has none.
std::string git_user_name() {
  if (auto from_files = git_user_name_from_files()) return *from_files;
  FILE* git = ::popen("git config user.name 2>/dev/null", "r");
  if (!git) return {};
  std::string out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, git)) out += buffer;
  const int status = ::pclose(git);
  return status == 0 ? trimmed(out) : std::string();
}

std::string login_name() {
  if (const passwd* pw = ::getpwuid(::geteuid()); pw && pw->pw_name) return pw->pw_name;
  return {};
}

std::string look_up_author() {
  for (auto* source : {+[] { return environment("SCENEMARK_AUTHOR"); }, +[] { return git_user_name(); },
                       +[] { return environment("USER"); }, +[] { return login_name(); }})
    if (std::string name = source(); !name.empty()) return name;
  return "unknown";
}

}  // namespace

const std::string& default_author() {
  static const std::string author = look_up_author();
  return author;
}

}  // namespace sm::ops
