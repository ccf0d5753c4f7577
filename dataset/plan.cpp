#include "dataset/plan.hpp"

#include <algorithm>

#include "dataset/layouts.hpp"
#include "dataset/stages.hpp"
#include "dataset/task_key.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

fs::path plan_path(const fs::path& work) { return work / "plan.json"; }
fs::path scene_output(const fs::path& work, const format::PlannedTask& task) { return work / "scenes" / task.name(); }
fs::path result_path(const fs::path& work, const format::PlannedTask& task) { return scene_output(work, task) / "result.json"; }
fs::path log_path(const fs::path& work, const format::PlannedTask& task) { return work / "logs" / (task.name() + ".log"); }

namespace {
// Whether `inner` is `outer` or lies inside it (both absolute and normal).
bool inside(const fs::path& inner, const fs::path& outer) {
  const fs::path relative = inner.lexically_relative(outer);
  return !relative.empty() && *relative.begin() != "..";
}
// The chunks a scene's frames are projected in; 0 when the plan has no `project` stage.
std::size_t projection_chunks(const format::DatasetPlan& plan) {
  for (const auto& stage : plan.stages)
    if (stage.name == "project") return static_cast<std::size_t>(std::stoul(stage.parameters.at("chunks")));
  return 0;
}

}  // namespace

std::vector<format::DatasetStage> task_stages(const format::DatasetPlan& plan, const format::PlannedTask& task) {
  const auto project = std::find_if(plan.stages.begin(), plan.stages.end(), [](const auto& s) { return s.name == "project"; });
  if (project == plan.stages.end()) return plan.stages;
  switch (task.phase) {
    case format::TaskPhase::scene: return {plan.stages.begin(), project};
    case format::TaskPhase::frames: return {*project};
    case format::TaskPhase::finish: return {project + 1, plan.stages.end()};
  }
  return {};
}

Result<PlanReport> make_plan(const PlanRequest& request) {
  auto layout = parse_layout(request.layout);
  if (!layout) return layout.error();
  auto stages = plan_stages(request.stages, request.settings, request.layout);
  if (!stages) return stages.error();
  auto listing = find_scenes(request.dataset, *layout);
  if (!listing) return listing.error();
  if (listing->scenes.empty())
    return Error(ErrorCode::not_found, "no " + request.layout + " scene in it (" +
                                           (*layout == Layout::generated ? "sub-folders holding scene.smk"
                                            : *layout == Layout::scenenn ? "sub-folders <id> holding <id>.ply"
                                                                          : "sub-folders holding <scene>_vh_clean_2.ply") + ")",
                 request.dataset.string());
  std::error_code ec;
  const fs::path work = fs::absolute(request.work, ec).lexically_normal();
  for (const auto& scene : listing->scenes)
    if (inside(work, scene.folder))
      return Error(ErrorCode::invalid_argument, "the work folder lies inside the scene folder " + scene.folder.string() +
                                                    " (its outputs would become the scene's inputs)", "-o");

  PlanReport report;
  report.ignored = listing->ignored;
  auto& plan = report.plan;
  plan.tool = tool_version();
  plan.layout = request.layout;
  plan.source = fs::absolute(request.dataset, ec).lexically_normal().string();
  plan.stages = std::move(*stages);
  // Scene tasks first, then every chunk of frames, then the finishes: each phase is one
  // contiguous range, one Slurm job array waiting for the one before (DS-9, DS-30).
  std::vector<std::string> fingerprints;
  for (const auto& scene : listing->scenes) {
    auto fingerprint = input_fingerprint(scene.folder);
    if (!fingerprint) return fingerprint.error();
    fingerprints.push_back(std::move(*fingerprint));
  }
  const auto add = [&](std::size_t s, format::TaskPhase phase, std::size_t chunk, std::size_t chunks,
                       std::vector<std::size_t> after) {
    format::PlannedTask t;
    t.index = plan.tasks.size();
    t.scene = listing->scenes[s].name;
    t.source = listing->scenes[s].folder.string();
    t.phase = phase;
    t.chunk = chunk;
    t.chunks = chunks;
    t.after = std::move(after);
    t.key = task_key(plan, t, fingerprints[s]);
    plan.tasks.push_back(std::move(t));
  };
  const std::size_t scenes = listing->scenes.size();
  for (std::size_t s = 0; s < scenes; ++s) add(s, format::TaskPhase::scene, 0, 1, {});
  if (const std::size_t chunks = projection_chunks(plan); chunks > 0) {
    for (std::size_t s = 0; s < scenes; ++s)
      for (std::size_t j = 0; j < chunks; ++j) add(s, format::TaskPhase::frames, j, chunks, {s});
    for (std::size_t s = 0; s < scenes; ++s) {
      std::vector<std::size_t> after{s};
      for (std::size_t j = 0; j < chunks; ++j) after.push_back(scenes + s * chunks + j);
      add(s, format::TaskPhase::finish, 0, 1, std::move(after));
    }
  }
  fs::create_directories(work, ec);
  if (ec) return Error(ErrorCode::io, "cannot create: " + ec.message(), work.string());
  report.file = plan_path(work);
  SM_TRY(format::write_dataset_plan(report.file, plan));
  return report;
}

Result<format::DatasetPlan> read_plan(const fs::path& work) {
  std::error_code ec;
  if (!fs::exists(plan_path(work), ec))
    return Error(ErrorCode::not_found, "no plan.json (make one with: scenemark dataset plan DIR --layout … -o WORK)", work.string());
  auto plan = format::read_dataset_plan(plan_path(work));
  if (!plan) return plan.error();
  // A plan.json is a file a hand may edit: what `plan` checked is checked again (DS-36).
  const std::string where = plan_path(work).string();
  if (!parse_layout(plan->layout))
    return Error(ErrorCode::corrupt_data, "unknown layout '" + plan->layout + "' (scannet, scenenn or generated)", where + ": layout");
  SM_TRY(check_stages(plan->stages, where));
  return plan;
}

}  // namespace sm::dataset
