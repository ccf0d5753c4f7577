#include "format/dataset_files.hpp"

#include <algorithm>

#include "format/atomic_file.hpp"
#include "format/json_dom.hpp"

namespace sm::format {

namespace {

using nlohmann::ordered_json;

Status write_json(const std::filesystem::path& path, const ordered_json& value) {
  const std::string text = value.dump(2) + "\n";
  return write_atomically(path, [&](int fd) { return write_all(fd, std::as_bytes(std::span(text.data(), text.size())), path.string()); });
}

// Reads a JSON object; `entry` is kept up to date by the caller's conversion so that a wrong
// type is reported at the entry it was found in.
Result<nlohmann::json> read_object(const std::filesystem::path& path) {
  auto text = read_file(path, std::size_t{1} << 30);
  if (!text) return text.error();
  auto doc = parse_json(*text, path.string());
  if (!doc) return doc.error();
  if (!doc->root.is_object()) return Error(ErrorCode::corrupt_data, "the top level is not a JSON object", path.string());
  return std::move(doc->root);
}

template <typename T>
T field(const nlohmann::json& object, const char* key, const T& fallback = T{}) {
  const auto it = object.find(key);
  if (it == object.end() || it->is_null()) return fallback;
  return it->get<T>();  // a wrong type throws nlohmann::json::type_error, reported by the caller
}

ordered_json to_json(const TaskResult& r) {
  ordered_json stages = ordered_json::array();
  for (const auto& s : r.stages) stages.push_back({{"name", s.name}, {"seconds", s.seconds}});
  return ordered_json{{"task", r.task},
                      {"scene", r.scene},
                      {"status", r.status},
                      {"key", r.key},
                      {"error", r.error},
                      {"failed_stage", r.failed_stage},
                      {"seconds", r.seconds},
                      {"peak_rss_kib", r.peak_rss_kib},
                      {"finished_utc", r.finished_utc},
                      {"stages", stages},
                      {"counts", r.counts},
                      {"warnings", r.warnings},
                      {"outputs", r.outputs},
                      {"context", r.context}};
}

constexpr std::string_view kPhaseNames[] = {"scene", "frames", "finish"};

}  // namespace

std::string_view phase_name(TaskPhase phase) { return kPhaseNames[static_cast<int>(phase)]; }

std::string PlannedTask::name() const {
  switch (phase) {
    case TaskPhase::frames: return scene + ".frames-" + std::to_string(chunk + 1) + "-of-" + std::to_string(chunks);
    case TaskPhase::finish: return scene + ".finish";
    case TaskPhase::scene: break;
  }
  return scene;
}

Status write_dataset_plan(const std::filesystem::path& path, const DatasetPlan& plan) {
  ordered_json stages = ordered_json::array();
  for (const auto& s : plan.stages) stages.push_back({{"name", s.name}, {"parameters", s.parameters}});
  ordered_json tasks = ordered_json::array();
  for (const auto& t : plan.tasks) {
    ordered_json task{{"index", t.index}, {"scene", t.scene}, {"source", t.source}, {"key", t.key}};
    if (t.phase != TaskPhase::scene || !t.after.empty()) {
      task["phase"] = phase_name(t.phase);
      task["chunk"] = t.chunk;
      task["chunks"] = t.chunks;
      task["after"] = t.after;
    }
    tasks.push_back(std::move(task));
  }
  return write_json(path, ordered_json{{"scenemark_dataset_plan", plan.version},
                                       {"tool", plan.tool},
                                       {"layout", plan.layout},
                                       {"source", plan.source},
                                       {"stages", stages},
                                       {"tasks", tasks}});
}

Result<DatasetPlan> read_dataset_plan(const std::filesystem::path& path) {
  auto root = read_object(path);
  if (!root) return root.error();
  std::string entry = "scenemark_dataset_plan";
  try {
    DatasetPlan plan;
    if (!root->contains("scenemark_dataset_plan"))
      return Error(ErrorCode::corrupt_data, "not a dataset plan (no scenemark_dataset_plan version)", path.string());
    plan.version = field<int>(*root, "scenemark_dataset_plan");
    if (plan.version != kDatasetPlanVersion)
      return Error(ErrorCode::unsupported, "plan version " + std::to_string(plan.version) + " (this scenemark reads " +
                                               std::to_string(kDatasetPlanVersion) + ")", path.string());
    entry = "tool";
    plan.tool = field<std::string>(*root, "tool");
    entry = "layout";
    plan.layout = field<std::string>(*root, "layout");
    entry = "source";
    plan.source = field<std::string>(*root, "source");
    const auto& stages = root->at("stages");
    for (std::size_t i = 0; i < stages.size(); ++i) {
      entry = "stages[" + std::to_string(i) + "]";
      plan.stages.push_back({field<std::string>(stages[i], "name"),
                             field<std::map<std::string, std::string>>(stages[i], "parameters")});
    }
    const auto& tasks = root->at("tasks");
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      entry = "tasks[" + std::to_string(i) + "]";
      PlannedTask t;
      t.index = field<std::size_t>(tasks[i], "index");
      t.scene = field<std::string>(tasks[i], "scene");
      t.source = field<std::string>(tasks[i], "source");
      t.key = field<std::string>(tasks[i], "key");
      if (t.index != i) return Error(ErrorCode::corrupt_data, "index " + std::to_string(t.index) + " out of order",
                                     json_where(path.string(), entry));
      if (t.scene.empty() || t.scene.find('/') != std::string::npos || t.scene.front() == '.')
        return Error(ErrorCode::corrupt_data, "scene name '" + t.scene + "' cannot name a folder", json_where(path.string(), entry));
      const std::string phase = field<std::string>(tasks[i], "phase", "scene");
      const auto known = std::find(std::begin(kPhaseNames), std::end(kPhaseNames), phase);
      if (known == std::end(kPhaseNames))
        return Error(ErrorCode::corrupt_data, "unknown phase '" + phase + "' (scene, frames or finish)", json_where(path.string(), entry));
      t.phase = static_cast<TaskPhase>(known - std::begin(kPhaseNames));
      t.chunk = field<std::size_t>(tasks[i], "chunk", 0);
      t.chunks = field<std::size_t>(tasks[i], "chunks", 1);
      t.after = field<std::vector<std::size_t>>(tasks[i], "after");
      if (t.chunks == 0 || t.chunk >= t.chunks)
        return Error(ErrorCode::corrupt_data, "chunk " + std::to_string(t.chunk) + " of " + std::to_string(t.chunks), json_where(path.string(), entry));
      for (const std::size_t a : t.after)
        if (a >= i) return Error(ErrorCode::corrupt_data, "waits for task " + std::to_string(a) + ", which does not come before it",
                                 json_where(path.string(), entry));
      plan.tasks.push_back(std::move(t));
    }
    return plan;
  } catch (const nlohmann::json::exception& e) {
    return Error(ErrorCode::corrupt_data, e.what(), json_where(path.string(), entry));
  }
}

Status write_task_result(const std::filesystem::path& path, const TaskResult& result) {
  return write_json(path, to_json(result));
}

Result<TaskResult> read_task_result(const std::filesystem::path& path) {
  auto root = read_object(path);
  if (!root) return root.error();
  try {
    TaskResult r;
    r.task = field<std::size_t>(*root, "task");
    r.scene = field<std::string>(*root, "scene");
    r.status = field<std::string>(*root, "status");
    if (r.status != "ok" && r.status != "failed")
      return Error(ErrorCode::corrupt_data, "status '" + r.status + "' is neither ok nor failed", json_where(path.string(), "status"));
    r.key = field<std::string>(*root, "key");
    r.error = field<std::string>(*root, "error");
    r.failed_stage = field<std::string>(*root, "failed_stage");
    r.seconds = field<double>(*root, "seconds");
    r.peak_rss_kib = field<std::uint64_t>(*root, "peak_rss_kib");
    r.finished_utc = field<std::string>(*root, "finished_utc");
    if (const auto it = root->find("stages"); it != root->end())
      for (const auto& s : *it) r.stages.push_back({field<std::string>(s, "name"), field<double>(s, "seconds")});
    r.counts = field<std::map<std::string, std::uint64_t>>(*root, "counts");
    r.warnings = field<std::vector<std::string>>(*root, "warnings");
    r.outputs = field<std::map<std::string, std::string>>(*root, "outputs");
    r.context = field<std::map<std::string, std::string>>(*root, "context");
    return r;
  } catch (const nlohmann::json::exception& e) {
    return Error(ErrorCode::corrupt_data, e.what(), path.string());
  }
}

Status write_dataset_summary(const std::filesystem::path& path, const DatasetSummary& summary) {
  ordered_json scenes = ordered_json::array();
  for (const auto& r : summary.scenes) scenes.push_back(to_json(r));
  return write_json(path, ordered_json{{"tool", summary.tool},
                                       {"work", summary.work},
                                       {"layout", summary.layout},
                                       {"tasks", summary.tasks},
                                       {"ok", summary.ok},
                                       {"failed", summary.failed},
                                       {"missing", summary.missing},
                                       {"seconds", summary.seconds},
                                       {"peak_rss_kib", summary.peak_rss_kib},
                                       {"scenes", scenes}});
}

}  // namespace sm::format
