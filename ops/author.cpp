#include "ops/author.hpp"

#include <pwd.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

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

// The name git records for this user; empty when git is missing or has none.
std::string git_user_name() {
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
