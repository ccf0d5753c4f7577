#include "app/change_meta.hpp"

#include <chrono>

#include "ops/author.hpp"
#include "ops/uuid_generator.hpp"

namespace sm::app {

ops::ChangeMeta change_meta(std::string title) {
  const std::string& author = ops::default_author();
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return {author, std::chrono::duration_cast<std::chrono::milliseconds>(now).count(), std::move(title), {}};
}

ops::Change background_change(ops::Uuid parent, const ops::ChangeMeta& meta) {
  ops::Change change;
  change.id = ops::UuidGenerator::random().next();
  change.parent = parent;
  change.author = meta.author;
  change.time_ms = meta.time_ms;
  change.title = meta.title;
  return change;
}

}  // namespace sm::app
