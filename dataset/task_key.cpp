#include "dataset/task_key.hpp"

#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <cstdio>
#include <cerrno>
#include <vector>

#include "format/input_file.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

std::string tool_version() { return SM_TOOL_VERSION; }

std::string hex_digits(std::uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

Result<std::string> input_fingerprint(const fs::path& folder) {
  std::error_code ec;
  std::vector<std::string> lines;
  fs::recursive_directory_iterator it(folder, fs::directory_options::none, ec);
  if (ec) return Error(ErrorCode::io, "cannot list the scene's inputs: " + ec.message(), folder.string());
  for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) return Error(ErrorCode::io, "cannot list the scene's inputs: " + ec.message(), folder.string());
    if (!it->is_regular_file(ec)) continue;
    const auto size = it->file_size(ec);
    const auto time = it->last_write_time(ec);
    if (ec) return Error(ErrorCode::io, "cannot stat: " + ec.message(), it->path().string());
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
    lines.push_back(it->path().lexically_relative(folder).generic_string() + '\t' + std::to_string(size) + '\t' +
                    std::to_string(ns) + '\n');
  }
  std::sort(lines.begin(), lines.end());
  std::string fingerprint;
  for (const auto& line : lines) fingerprint += line;
  return fingerprint;
}

std::string task_key(const format::DatasetPlan& plan, const format::PlannedTask& task, const std::string& fingerprint) {
  std::string text = tool_version() + '\n' + plan.layout + '\n';
  if (task.phase != format::TaskPhase::scene)
    text += std::string(format::phase_name(task.phase)) + ' ' + std::to_string(task.chunk) + '/' + std::to_string(task.chunks) + '\n';
  for (const auto& stage : plan.stages) {
    text += stage.name;
    for (const auto& [name, value] : stage.parameters) text += ' ' + name + '=' + value;
    text += '\n';
  }
  text += fingerprint;
  return hex_digits(XXH3_64bits(text.data(), text.size()));
}

Result<std::string> current_task_key(const format::DatasetPlan& plan, std::size_t index) {
  if (index >= plan.tasks.size())
    return Error(ErrorCode::out_of_range, "task " + std::to_string(index) + " is not in the plan (it has " +
                                              std::to_string(plan.tasks.size()) + " tasks: 0 … " +
                                              std::to_string(plan.tasks.size() ? plan.tasks.size() - 1 : 0) + ")");
  auto fingerprint = input_fingerprint(plan.tasks[index].source);
  if (!fingerprint) return fingerprint.error();
  return task_key(plan, plan.tasks[index], *fingerprint);
}

Result<std::string> file_digest(const fs::path& path) {
  auto file = format::InputFile::open(path);
  if (!file) return file.error();
  XXH64_state_t* state = XXH64_createState();
  XXH64_reset(state, 0);
  std::vector<char> buffer(1 << 20);
  bool failed = false;
  for (;;) {
    const ssize_t got = ::read(file->fd(), buffer.data(), buffer.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) failed = true;
    if (got <= 0) break;
    XXH64_update(state, buffer.data(), static_cast<std::size_t>(got));
  }
  const std::uint64_t digest = XXH64_digest(state);
  XXH64_freeState(state);
  if (failed) return Error(ErrorCode::io, "cannot read", path.string());
  return hex_digits(digest);
}

}  // namespace sm::dataset
