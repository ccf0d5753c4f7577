#include "dataset/plan.hpp"

#include "dataset/layouts.hpp"
#include "dataset/stages.hpp"
#include "dataset/task_key.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

fs::path plan_path(const fs::path& work) { return work / "plan.json"; }
fs::path scene_output(const fs::path& work, const format::PlannedTask& task) { return work / "scenes" / task.scene; }
fs::path result_path(const fs::path& work, const format::PlannedTask& task) { return scene_output(work, task) / "result.json"; }
fs::path log_path(const fs::path& work, const format::PlannedTask& task) { return work / "logs" / (task.scene + ".log"); }

namespace {
// Whether `inner` is `outer` or lies inside it (both absolute and normal).
bool inside(const fs::path& inner, const fs::path& outer) {
  const fs::path relative = inner.lexically_relative(outer);
  return !relative.empty() && *relative.begin() != "..";
}
}  // namespace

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
  for (const auto& scene : listing->scenes) {
    auto fingerprint = input_fingerprint(scene.folder);
    if (!fingerprint) return fingerprint.error();
    plan.tasks.push_back({plan.tasks.size(), scene.name, scene.folder.string(), task_key(plan, *fingerprint)});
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
  for (const auto& stage : plan->stages) {
    const Stage* known = find_stage(stage.name);
    if (!known) return Error(ErrorCode::unsupported, "stage '" + stage.name + "' is unknown to this scenemark", plan_path(work).string());
    if (!known->unavailable.empty())
      return Error(ErrorCode::unsupported, "stage '" + stage.name + "' cannot run: " + known->unavailable, plan_path(work).string());
  }
  return plan;
}

}  // namespace sm::dataset
