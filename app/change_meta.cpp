#include "app/change_meta.hpp"

#include <chrono>
#include <cstdlib>

namespace sm::app {

ops::ChangeMeta change_meta(std::string title) {
  std::string author;
  if (const char* a = std::getenv("SCENEMARK_AUTHOR")) author = a;
  if (author.empty())
    if (const char* u = std::getenv("USER")) author = u;
  if (author.empty()) author = "unknown";
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return {author, std::chrono::duration_cast<std::chrono::milliseconds>(now).count(), std::move(title), {}};
}

}  // namespace sm::app
