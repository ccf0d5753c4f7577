// Each function calls what its verb calls, with the GIL released around the work.
#include "python/pipeline.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "format/command_run.hpp"
#include "format/label_table.hpp"
#include "format/scannet_interop.hpp"
#include "format/scene_import.hpp"
#include "ops/evaluate.hpp"
#include "python/document_view.hpp"
#include "python/errors.hpp"
#include "python/progress.hpp"

namespace py = pybind11;

namespace sm::python {

namespace {

using Path = std::filesystem::path;

// Runs `work` without the GIL; its Result comes back, or its error is raised (as is an exception
// the progress callback raised meanwhile).
template <typename Work>
auto released(ProgressCallback& progress, Work&& work) {
  std::optional<decltype(work())> result;
  {
    py::gil_scoped_release release;
    result.emplace(work());
  }
  progress.rethrow();
  return value_or_raise(std::move(*result));
}

std::optional<format::LabelTable> label_table(const std::optional<Path>& tsv) {
  if (!tsv) return std::nullopt;
  return value_or_raise(format::read_label_table(*tsv));
}

void warn(const std::vector<std::string>& warnings) {
  py::object warn = py::module_::import("warnings").attr("warn");
  for (const auto& w : warnings) warn(w, data_warning(), 2);
}

// The shared tail of the importers: the document written at `output` over what was read.
py::dict create(const format::SceneImport& scene, const Path& output, bool force,
                const std::optional<std::string>& author, ProgressCallback& progress) {
  progress("writing", 0, 1);
  released(progress, [&]() -> Result<bool> {
    auto store = format::create_document(output, scene, format::change_meta(author.value_or(""), ""), force);
    if (!store) return store.error();
    return true;
  });
  progress("writing", 1, 1);
  py::dict out;
  out["title"] = scene.title;
  out["summary"] = scene.summary;
  out["warnings"] = scene.warnings;
  return out;
}

py::dict import_mesh(const Path& mesh, const Path& output, bool force, std::optional<std::string> author,
                     py::object callback) {
  ProgressCallback progress(std::move(callback));
  progress("reading", 0, 1);
  auto scene = released(progress, [&] { return format::read_mesh_import(mesh); });
  progress("reading", 1, 1);
  return create(scene, output, force, author, progress);
}

py::dict import_scannet(const Path& folder, const Path& output, const std::optional<Path>& tsv, bool force,
                        bool allow_unknown_labels, bool strict, std::optional<std::string> author, py::object callback) {
  ProgressCallback progress(std::move(callback));
  const auto table = label_table(tsv);
  progress("reading", 0, 1);
  auto scene = released(progress, [&] {
    return format::read_scannet_import(folder, {table ? &*table : nullptr, allow_unknown_labels});
  });
  progress("reading", 1, 1);
  warn(scene.warnings);
  check(format::refuse_warnings(scene.warnings, strict));
  return create(scene, output, force, author, progress);
}

py::dict segment(const Path& document, const std::string& mode, std::optional<double> k,
                 std::optional<std::uint32_t> min_size, std::optional<double> smoothing, std::optional<double> gamma, bool no_regions,
                 std::optional<std::string> author, py::object callback) {
  ProgressCallback progress(std::move(callback));
  const ops::SegmentFlags flags{mode, k, smoothing, min_size, gamma, no_regions, false};
  const auto request = value_or_raise(ops::segment_request(flags));
  auto store = open_store(document, format::OpenMode::write);
  progress("segmenting", 0, 1);
  const auto report = released(progress, [&]() -> Result<ops::SegmentReport> {
    ops::SegmentReport result;
    auto done = store->edit(format::change_meta(author.value_or(""), ops::segment_title(flags)),
                            [&](ops::ChangeBuilder& b) -> Status {
                              auto r = ops::segment(b, request);
                              if (!r) return r.error();
                              result = *r;
                              return {};
                            });
    if (!done) return done.error();
    SM_TRY(format::finish_command(*store));
    return result;
  });
  progress("segmenting", 1, 1);
  py::dict out;
  out["supervertices"] = report.supervertices;
  out["regions"] = report.regions;
  out["graph_seconds"] = report.graph_seconds;
  out["mrf_seconds"] = report.mrf_seconds;
  return out;
}

py::dict export_scannet(const Path& document, const Path& output, const std::optional<Path>& tsv,
                        std::optional<std::string> scene, std::optional<std::string> labels_ply_ids, bool force,
                        py::object callback) {
  ProgressCallback progress(std::move(callback));
  const auto table = label_table(tsv);
  format::ScannetExportOptions o;
  o.scene = scene.value_or("");
  o.table = table ? &*table : nullptr;
  o.overwrite = force;
  if (labels_ply_ids) {
    if (*labels_ply_ids != "nyu40" && *labels_ply_ids != "scannet")
      raise_usage("labels_ply_ids: \"" + *labels_ply_ids + "\" is neither nyu40 nor scannet");
    o.labels_ply = *labels_ply_ids == "nyu40" ? format::LabelsPlyIds::nyu40 : format::LabelsPlyIds::scannet_id;
  }
  auto store = open_store(document, format::OpenMode::read);
  progress("writing", 0, 1);
  const auto written = released(progress, [&] { return format::write_scannet_scene(output, store->history().current(), o); });
  progress("writing", 1, 1);
  warn(written.warnings);
  py::dict out;
  out["scene"] = written.scene;
  out["segments"] = written.segments;
  out["groups"] = written.groups;
  out["poses"] = written.poses;
  out["frames"] = written.frames;
  out["warnings"] = written.warnings;
  return out;
}

py::dict project(const Path& document, std::optional<std::vector<std::size_t>> frames, bool align, bool depth_test,
                 bool filter, bool no_local_shape, bool no_continuity, bool no_smoothness, bool no_edge_gate,
                 std::optional<double> kappa1, std::optional<double> kappa2, std::optional<int> candidates,
                 std::optional<double> delta, std::optional<int> contour_step, std::optional<std::string> author,
                 py::object callback) {
  ProgressCallback progress(std::move(callback));
  ops::ProjectFlags flags{frames.value_or(std::vector<std::size_t>{}), align, depth_test, filter, no_local_shape,
                          no_continuity, no_smoothness, no_edge_gate, {}, false, false};
  if (kappa1) flags.alignment.kappa1 = *kappa1;
  if (kappa2) flags.alignment.kappa2 = *kappa2;
  if (candidates) flags.alignment.candidates = *candidates;
  if (delta) flags.alignment.search_radius_fraction = *delta;
  if (contour_step) flags.alignment.contour_step = *contour_step;
  auto request = value_or_raise(ops::project_request(flags));
  auto store = open_store(document, format::OpenMode::write);
  ops::ProjectReport report;
  const auto command = format::project_command(
      format::document_folder(document), request, [&](std::size_t done, std::size_t total) { progress("projecting", done, total); }, report,
      &progress.cancel());
  const auto outcome = released(progress, [&]() -> Result<format::CommandOutcome> {
    auto done = format::run_command(*store, format::change_meta(author.value_or(""), ""), command);
    if (!done) return done.error();
    SM_TRY(format::finish_command(*store));
    return done;
  });
  py::dict out;
  out["said"] = outcome.said;
  out["frames"] = report.frames;
  out["objects"] = report.objects;
  out["contours"] = report.contours;
  out["seconds"] = report.seconds;
  return out;
}

py::dict evaluate_oce(const Path& document, const Path& truth, const std::string& level, bool area,
                      unsigned boundary_tolerance) {
  if (level != "supervertex" && level != "region") raise_usage("level: \"" + level + "\" is neither supervertex nor region");
  if (boundary_tolerance > 100) raise_usage("boundary_tolerance: " + std::to_string(boundary_tolerance) + " is above 100");
  ProgressCallback none{py::none()};
  auto doc = open_store(document, format::OpenMode::read);
  auto ground = open_store(truth, format::OpenMode::read);
  ops::OceRequest request;
  request.level = level == "supervertex" ? ops::Level::supervertex : ops::Level::region;
  request.area_weighted = area;
  request.boundary_tolerance = boundary_tolerance;
  const auto r = released(none, [&] { return ops::evaluate_oce(doc->history().current(), ground->history().current(), request); });
  py::dict out;  // the keys of `scenemark eval oce --json`
  out["oce"] = r.oce;
  out["e_gs"] = r.error_gs;
  out["e_sg"] = r.error_sg;
  out["objects"] = r.objects;
  out["segments"] = r.segments;
  out["level"] = level;
  return out;
}

}  // namespace

void register_pipeline(py::module_& m) {
  const auto progress = py::arg("progress") = py::none();
  m.def("import_mesh", &import_mesh, py::arg("mesh"), py::kw_only(), py::arg("output"), py::arg("force") = false,
        py::arg("author") = py::none(), progress,
        "A new document from a PLY or OBJ mesh (`scenemark import MESH -o OUTPUT`).");
  m.def("import_scannet", &import_scannet, py::arg("folder"), py::kw_only(), py::arg("output"), py::arg("tsv") = py::none(),
        py::arg("force") = false, py::arg("allow_unknown_labels") = false, py::arg("strict") = false,
        py::arg("author") = py::none(), progress,
        "A new document from a ScanNet scan folder (`scenemark import scannet FOLDER -o OUTPUT`); warnings are "
        "issued as scenemark.DataWarning and returned.");
  m.def("segment", &segment, py::arg("document"), py::kw_only(), py::arg("mode") = "scan", py::arg("k") = py::none(),
        py::arg("min_size") = py::none(), py::arg("smoothing") = py::none(), py::arg("gamma") = py::none(),
        py::arg("no_regions") = false, py::arg("author") = py::none(), progress,
        "Segments the mesh: supervertices, then MRF regions, one change (`scenemark segment`).");
  m.def("export_scannet", &export_scannet, py::arg("document"), py::kw_only(), py::arg("output"),
        py::arg("tsv") = py::none(), py::arg("scene") = py::none(), py::arg("labels_ply_ids") = py::none(),
        py::arg("force") = false, progress, "Writes a ScanNet scan folder (`scenemark export scannet DOC -o OUTPUT`).");
  m.def("project", &project, py::arg("document"), py::kw_only(), py::arg("frames") = py::none(), py::arg("align") = false,
        py::arg("depth_test") = false, py::arg("filter") = false, py::arg("no_local_shape") = false,
        py::arg("no_continuity") = false, py::arg("no_smoothness") = false, py::arg("no_edge_gate") = false,
        py::arg("kappa1") = py::none(), py::arg("kappa2") = py::none(), py::arg("candidates") = py::none(),
        py::arg("delta") = py::none(), py::arg("contour_step") = py::none(), py::arg("author") = py::none(), progress,
        "2D masks of the frames: the regions projected (and aligned with align=True), one change (`scenemark project`). "
        "progress(\"projecting\", done, total) after each frame.");
  m.def("evaluate_oce", &evaluate_oce, py::arg("document"), py::kw_only(), py::arg("truth"), py::arg("level") = "region",
        py::arg("area") = false, py::arg("boundary_tolerance") = 0,
        "Object-level Consistency Error against a ground truth (`scenemark eval oce --json`'s keys).");
}

}  // namespace sm::python
