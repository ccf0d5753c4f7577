#include "dataset/collect.hpp"

#include <algorithm>
#include <optional>

#include "algorithms/contact_sheet.hpp"
#include "dataset/plan.hpp"
#include "dataset/task_key.hpp"
#include "format/image_io.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

Result<CollectReport> collect(const fs::path& work) {
  auto plan = read_plan(work);
  if (!plan) return plan.error();
  CollectReport report;
  auto& summary = report.summary;
  std::error_code ec;
  summary.tool = tool_version();
  summary.work = fs::absolute(work, ec).lexically_normal().string();
  summary.layout = plan->layout;
  summary.tasks = plan->tasks.size();

  std::vector<std::optional<algo::RgbImage>> pictures;
  std::vector<bool> on_sheet;  // the tasks that render their scene: one tile per scene (DS-24)
  for (const auto& task : plan->tasks) {
    const auto stages = task_stages(*plan, task);
    on_sheet.push_back(std::any_of(stages.begin(), stages.end(), [](const auto& s) { return s.name == "render"; }));
    auto result = format::read_task_result(result_path(work, task));
    format::TaskResult r;
    if (result) {
      r = std::move(*result);
    } else {
      r.task = task.index;
      r.scene = task.scene;
      r.status = "missing";
      // No result file: never run, or killed before it could write one. Anything else (a
      // damaged file) is said as it is.
      if (fs::exists(result_path(work, task), ec)) r.error = result.error().what();
    }
    if (r.status == "ok") {
      ++summary.ok;
    } else if (r.status == "failed") {
      ++summary.failed;
      report.failed.push_back(task.index);
    } else {
      ++summary.missing;
      report.missing.push_back(task.index);
    }
    summary.seconds += r.seconds;
    summary.peak_rss_kib = std::max(summary.peak_rss_kib, r.peak_rss_kib);
    std::optional<algo::RgbImage> picture;
    if (r.status == "ok")
      if (auto image = format::read_image(scene_output(work, task) / "thumbnail.png")) picture = std::move(*image);
    pictures.push_back(std::move(picture));
    summary.scenes.push_back(std::move(r));
  }

  report.summary_file = work / "summary.json";
  SM_TRY(format::write_dataset_summary(report.summary_file, summary));

  std::vector<algo::ContactSheetTile> tiles;
  for (std::size_t i = 0; i < summary.scenes.size(); ++i) {
    if (!on_sheet[i]) continue;
    const auto& r = summary.scenes[i];
    std::string caption = plan->tasks[i].scene;
    if (r.status == "ok" && r.counts.count("regions")) caption += ": " + std::to_string(r.counts.at("regions")) + " regions";
    if (r.status == "failed") caption += ": FAILED" + (r.failed_stage.empty() ? "" : " (" + r.failed_stage + ")");
    if (r.status == "missing") caption += ": not run";
    tiles.push_back({pictures[i] ? &*pictures[i] : nullptr, caption, r.status != "ok"});
  }
  report.contact_sheet = work / "contact_sheet.png";
  // Tiles shrink as scenes grow in number, so that the sheet of a whole ScanNet (1,513 scans)
  // stays about 4,000 pixels wide.
  algo::ContactSheetOptions sheet;
  int columns = 1;
  while (static_cast<std::size_t>(columns) * static_cast<std::size_t>(columns) < tiles.size()) ++columns;
  sheet.tile_width = std::clamp(4000 / columns - sheet.gap, 64, 320);
  sheet.tile_height = sheet.tile_width * 3 / 4;
  sheet.caption_height = std::clamp(sheet.tile_height / 10, 12, 22);
  SM_TRY(format::write_image(report.contact_sheet, algo::contact_sheet(tiles, sheet), format::PngEffort::fast));
  return report;
}

}  // namespace sm::dataset
