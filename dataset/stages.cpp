#include "dataset/stages.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>

#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "format/frame_images.hpp"
#include "format/journal.hpp"
#include "format/label_table.hpp"
#include "format/rgbd_frames.hpp"
#include "format/camera_poses.hpp"
#include "format/image_io.hpp"
#include "format/mesh_io.hpp"
#include "format/scannet_interop.hpp"
#include "format/scenenn_interop.hpp"
#include "ops/project_masks.hpp"
#include "ops/reconstruct.hpp"
#include "ops/render.hpp"
#include "ops/segment.hpp"
#include "ops/summary.hpp"
#include "ops/vertex_colors.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

ops::UuidGenerator TaskContext::ids() const {
  std::uint64_t seed = 0;
  for (const char ch : task.key) seed = seed * 131 + static_cast<unsigned char>(ch);
  return ops::UuidGenerator(seed);
}

ops::ChangeMeta TaskContext::meta(std::string title) const {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return {"scenemark dataset", std::chrono::duration_cast<std::chrono::milliseconds>(now).count(), std::move(title), ""};
}

namespace {

Error stage_error(const std::string& stage, const std::string& what) {
  return Error(ErrorCode::invalid_argument, what, "stage " + stage);
}

Result<double> number(const StageParameters& p, const std::string& stage, const std::string& name) {
  const std::string& text = p.at(name);
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size())
    return stage_error(stage, name + "=" + text + " is not a number");
  return value;
}

}  // namespace

void count_document(TaskContext& c) {
  const auto s = ops::summarize(*c.document);
  c.counts["vertices"] = s.vertices;
  c.counts["faces"] = s.faces;
  c.counts["supervertices"] = s.supervertices;
  c.counts["regions"] = s.regions;
  c.counts["labelled_regions"] = s.labelled_regions;
  c.counts["labels"] = s.labels.size();
  c.counts["frames"] = s.frames;
  c.counts["masks"] = s.masks;
}

namespace {

void add_warnings(TaskContext& c, const std::vector<std::string>& warnings) {
  c.warnings.insert(c.warnings.end(), warnings.begin(), warnings.end());
}

// -- import: the scene's document from the dataset's own files --

// The import stage's `tsv`: a path relative to the dataset folder, or absolute; null when empty.
Result<std::unique_ptr<format::LabelTable>> stage_label_table(const TaskContext& c, const StageParameters& p) {
  const std::string& tsv = p.at("tsv");
  if (tsv.empty()) return std::unique_ptr<format::LabelTable>();
  auto table = format::read_label_table(fs::path(c.plan.source) / tsv);  // an absolute tsv replaces the folder
  if (!table) return table.error().within("import: tsv=" + tsv);
  return std::make_unique<format::LabelTable>(std::move(*table));
}

Status run_import(TaskContext& c, const StageParameters& p) {
  const fs::path source = c.task.source;
  if (c.plan.layout == "generated") {
    // A generated scene folder already holds the document an annotator receives.
    auto store = format::DocumentStore::open(source / "scene.smk", format::OpenMode::read);
    if (!store) return store.error();
    const auto& h = store->history();
    auto restored = ops::History::restored(h.base(), h.changes(), h.current(), c.ids());
    if (!restored) return restored.error();
    c.document.emplace(std::move(*restored));
  } else if (c.plan.layout == "scannet") {
    auto table = stage_label_table(c, p);
    if (!table) return table.error();
    auto scene = format::read_scannet_scene(source, {table->get(), p.at("allow_unknown_labels") == "yes"});
    if (!scene) return scene.error();
    add_warnings(c, scene->warnings);
    c.document.emplace(model::Document(scene->mesh), c.ids());
    auto recorded = c.document->edit(c.meta("Import ScanNet " + c.task.scene), [&](ops::ChangeBuilder& b) {
      return format::record_annotation(b, std::move(scene->annotation));
    });
    if (!recorded) return recorded.error();
  } else if (c.plan.layout == "scenenn") {
    auto table = stage_label_table(c, p);
    if (!table) return table.error();
    auto scene = format::read_scenenn_scene(source, table->get());
    if (!scene) return scene.error();
    add_warnings(c, scene->warnings);
    c.document.emplace(model::Document(scene->mesh), c.ids());
    auto recorded = c.document->edit(c.meta("Import SceneNN " + scene->scene), [&](ops::ChangeBuilder& b) {
      return format::record_annotation(b, std::move(scene->annotation));
    });
    if (!recorded) return recorded.error();
  } else {
    return stage_error("import", "unknown layout '" + c.plan.layout + "'");  // read_plan refuses it first (DS-36)
  }
  count_document(c);
  return {};
}

// -- segment: supervertices and MRF regions (spec/segmentation.md) --

Result<ops::SegmentRequest> segment_request(const StageParameters& p) {
  const auto mode = ops::segment_mode(p.at("mode"));
  if (!mode) return stage_error("segment", "mode=" + p.at("mode") + " is not scan, paper or scannet");
  ops::SegmentRequest r = ops::SegmentRequest::of(*mode);
  if (!p.at("k").empty()) {
    auto k = number(p, "segment", "k");
    if (!k) return k.error();
    r.graph.k = *k;
  }
  if (!p.at("min_size").empty()) {
    auto n = number(p, "segment", "min_size");
    if (!n) return n.error();
    if (*n < 1 || *n != static_cast<double>(static_cast<std::uint32_t>(*n)))
      return stage_error("segment", "min_size=" + p.at("min_size") + " is not a positive whole number");
    r.graph.min_size = static_cast<std::uint32_t>(*n);
  }
  if (!p.at("smoothing").empty()) {
    auto s = number(p, "segment", "smoothing");
    if (!s) return s.error();
    r.graph.smoothing = *s;
  }
  if (!p.at("gamma").empty()) {
    auto gamma = number(p, "segment", "gamma");
    if (!gamma) return gamma.error();
    r.mrf.gamma = *gamma;
  }
  r.group_regions = p.at("regions") == "yes";
  r.keep_labels = p.at("labels") == "keep";
  if (auto problem = r.validate(); !problem.empty()) return stage_error("segment", problem);
  return r;
}

Status run_segment(TaskContext& c, const StageParameters& p) {
  auto request = segment_request(p);
  if (!request) return request.error();
  ops::CarriedLabels carried;
  auto done = c.document->edit(c.meta("Segment (" + p.at("mode") + ")"), [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::segment(b, *request);
    if (!r) return r.error();
    carried = r->labels;
    return {};
  });
  if (!done) return done.error();
  // SEG-40, DS-5: what became of the imported labels is in the result, never silent.
  if (carried.labelled_before > 0) {
    c.counts["labelled_regions_before_segment"] = carried.labelled_before;
    if (!request->keep_labels)
      c.warnings.push_back("segment: labels=discard dropped the labels of " + std::to_string(carried.labelled_before) +
                           " regions");
  }
  count_document(c);
  return {};
}

// -- export: the dataset's interchange format (spec/interop.md) --

std::size_t count_files(const fs::path& dir) {
  std::error_code ec;
  std::size_t n = 0;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) ++n;
  return n;
}

Status run_export(TaskContext& c, const StageParameters& p) {
  const auto& doc = c.document->current();
  const fs::path out = c.output / "export";
  const std::string& format = p.at("format");
  if (format == "scannet") {
    format::ScannetExportOptions o;
    o.scene = c.task.scene;
    auto written = format::write_scannet_scene(out, doc, o);
    if (!written) return written.error();
    add_warnings(c, written->warnings);
  } else if (format == "scenenn") {
    auto written = format::write_scenenn_scene(out, doc, {c.task.scene, false});
    if (!written) return written.error();
    add_warnings(c, written->warnings);
  } else {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) return Error(ErrorCode::io, "cannot create: " + ec.message(), out.string());
    const auto colors = ops::vertex_colors(doc, *ops::parse_color_by(p.at("color_by")));
    SM_TRY(format::write_ply(out / (c.task.scene + ".ply"), doc.mesh(), colors));
  }
  c.counts["exported_files"] = count_files(out);
  return {};
}

// -- render: the picture the contact sheet shows (DS-24) --

Status run_render(TaskContext& c, const StageParameters& p) {
  ops::RenderRequest request;
  request.color_by = *ops::parse_color_by(p.at("color_by"));
  auto view = ops::RenderView::parse(p.at("view"));
  if (!view) return view.error();
  request.view = *view;
  auto width = number(p, "render", "width"), height = number(p, "render", "height");
  if (!width) return width.error();
  if (!height) return height.error();
  request.width = static_cast<int>(*width);
  request.height = static_cast<int>(*height);
  auto image = ops::render(c.document->current(), request);
  if (!image) return image.error();
  return format::write_image(c.output / "thumbnail.png", *image, format::PngEffort::fast);
}

Status check_size(const StageParameters& p, const char* name) {
  auto v = number(p, "render", name);
  if (!v) return v.error();
  if (*v < 16 || *v > 4096 || *v != static_cast<double>(static_cast<int>(*v)))
    return stage_error("render", std::string(name) + "=" + p.at(name) + " is not a whole number of pixels in 16 … 4096");
  return {};
}

// -- reconstruct: the scene's mesh fused from its RGB-D frames (spec/reconstruction.md) --

Status run_reconstruct(TaskContext& c, const StageParameters& p) {
  const fs::path source = c.task.source;
  const auto format = format::parse_trajectory_format(p.at("format"));
  auto trajectory = format::read_trajectory(source / p.at("trajectory"), *format);
  if (!trajectory) return trajectory.error();
  add_warnings(c, trajectory->warnings);
  auto paths = format::pair_rgbd_frames(source, *trajectory, *format, true);
  if (!paths) return paths.error();
  auto intrinsics = format::read_intrinsics(source / "intrinsics.txt", {});
  if (!intrinsics) return intrinsics.error();
  ops::ReconstructOptions options;
  auto voxel = number(p, "reconstruct", "voxel");
  if (!voxel) return voxel.error();
  options.tsdf.voxel_size = *voxel;
  options.tsdf.truncation = 4 * *voxel;
  auto scale = number(p, "reconstruct", "depth_scale");
  if (!scale) return scale.error();
  options.depth_scale = *scale;
  if (const std::string problem = options.validate(); !problem.empty()) return stage_error("reconstruct", problem);
  // Frame images are kept relative to the scene's input folder, where every stage reads them.
  const auto frames = format::reconstruct_frames(*paths, {*intrinsics, std::nullopt, Eigen::Matrix4d::Identity()}, source);
  const auto load = [&](std::size_t i) { return format::read_rgbd_images((*paths)[i].color, (*paths)[i].depth); };
  auto result = ops::reconstruct(frames, load, options, c.meta("Reconstruct " + std::to_string(frames.size()) + " frames"));
  if (!result) return result.error();
  const auto& h = result->history;
  auto restored = ops::History::restored(h.base(), h.changes(), h.current(), c.ids());
  if (!restored) return restored.error();
  c.document.emplace(std::move(*restored));
  count_document(c);
  c.counts["unseen_vertices"] = result->stats.unseen_vertices;
  return {};
}

// -- project: the regions projected (and aligned) into one chunk of the scene's frames (DS-9) --

bool yes(const StageParameters& p, const char* name) { return p.at(name) == "yes"; }

Status run_project(TaskContext& c, const StageParameters& p) {
  const model::Document& doc = c.document->current();
  const std::size_t total = doc.frames().size();
  if (total == 0) return stage_error("project", "the scene has no frames to project");
  ops::ProjectRequest request;
  request.depth_test = yes(p, "depth_test");
  request.agreement_filter = yes(p, "filter");
  request.align = yes(p, "align");
  // Chunk j of N takes the frames [j·F/N, (j+1)·F/N): the chunks tile the sequence whatever F is.
  const std::size_t first = c.task.chunk * total / c.task.chunks, last = (c.task.chunk + 1) * total / c.task.chunks;
  for (std::size_t i = first; i < last; ++i) request.frames.push_back(i);
  c.counts["frames"] = total;
  c.counts["chunk_frames"] = last - first;
  if (request.frames.empty()) return {};  // more chunks than frames: this one has none
  const model::Uuid base = c.document->head();
  ops::ProjectReport report;
  auto change = c.document->edit(c.meta("Project frames " + std::to_string(first) + "–" + std::to_string(last - 1)),
                                 [&](ops::ChangeBuilder& b) -> Status {
                                   auto r = ops::project_masks(b, request, format::frame_image_source(c.task.source, b.document()));
                                   if (!r) return r.error();
                                   report = *r;
                                   return {};
                                 });
  if (!change) return change.error();
  c.counts["masks"] = report.frames;
  c.counts["contours_aligned"] = report.contours;
  if (!*change) return {};
  // The chunk's masks as a journal over the scene task's document: the finish task checks that
  // it follows the same document and applies it (DS-9).
  std::vector<std::byte> bytes = format::encode_journal_header(base);
  const auto record = format::encode_journal_record(**change);
  bytes.insert(bytes.end(), record.begin(), record.end());
  const fs::path file = c.output / kChunkMasksFile;
  return format::write_atomically(file, [&](int fd) { return format::write_all(fd, bytes, file.string()); });
}

const std::vector<std::string> kColorBy{"rgb", "supervertex", "region", "label"};
const std::vector<std::string> kYesNo{"yes", "no"};

std::vector<Stage> make_registry() {
  std::vector<Stage> stages;
  stages.push_back({"import",
                    "the scene's document from the dataset's files (ScanNet scan, SceneNN scene, generated scene.smk)",
                    {{"allow_unknown_labels", "no", "ScanNet: labels missing from the label table are warnings", {"yes", "no"}},
                     {"tsv", "", "ScanNet, SceneNN: the label table (e.g. scannetv2-labels.combined.tsv), absolute or relative "
                      "to the dataset folder; empty: the built-in table", {}}},
                    true,
                    {},
                    run_import});
  stages.push_back({"reconstruct",
                    "the mesh by TSDF fusion of the scene's RGB-D frames (color/, depth/, a trajectory, intrinsics.txt)",
                    {{"trajectory", "trajectory.log", "the camera poses, in the scene's folder", {}},
                     {"format", "redwood", "the trajectory's format", {"redwood", "tum", "scannet", "plain"}},
                     {"voxel", "0.01", "voxel size, metres (truncation: 4 voxels)", {}},
                     {"depth_scale", "1000", "depth units per metre", {}}},
                    true,
                    [](const StageParameters& p) -> Status {
                      for (const char* name : {"voxel", "depth_scale"}) {
                        auto v = number(p, "reconstruct", name);
                        if (!v) return v.error();
                        if (!(*v > 0)) return stage_error("reconstruct", std::string(name) + "=" + p.at(name) + " is not positive");
                      }
                      const std::string& t = p.at("trajectory");
                      if (t.empty() || fs::path(t).is_absolute() || t.find("..") != std::string::npos)
                        return stage_error("reconstruct", "trajectory=" + t + " is not a file name inside the scene's folder");
                      return {};
                    },
                    run_reconstruct});
  stages.push_back({"segment",
                    "supervertices, then MRF regions (spec/segmentation.md)",
                    {{"mode", "scan", "scan (k referred to the resolution, colour-contrast regions), the paper's parameters or ScanNet's Segmentator", {"scan", "paper", "scannet"}},
                     {"k", "", "contrast threshold (mode default when empty)", {}},
                     {"min_size", "", "minimum supervertex size in vertices (default 20)", {}},
                     {"smoothing", "", "normal smoothing, paper mode (default 0.5)", {}},
                     {"gamma", "", "Potts weight of the MRF grouping (empty: the mode's, scan 1, paper and scannet 0.5)", {}},
                     {"regions", "yes", "group supervertices into regions", {"yes", "no"}},
                     {"labels", "keep", "the imported labels: carried onto the new regions by vertex majority, or dropped (SEG-40)",
                      {"keep", "discard"}}},
                    false,
                    [](const StageParameters& p) -> Status {
                      auto r = segment_request(p);
                      if (!r) return r.error();
                      return {};
                    },
                    run_segment});
  stages.push_back({"project",
                    "2D masks of the regions in every frame (paper §8), in chunks of frames (DS-9)",
                    {{"chunks", "4", "tasks a scene's frames are split into (1 … 1000)", {}},
                     {"align", "no", "align the projected contours to the colour images' edges", kYesNo},
                     {"depth_test", "no", "drop pixels the sensor depth disagrees with", kYesNo},
                     {"filter", "no", "ScanNet's 5×5 agreement filter", kYesNo}},
                    false,
                    [](const StageParameters& p) -> Status {
                      auto n = number(p, "project", "chunks");
                      if (!n) return n.error();
                      if (*n < 1 || *n > 1000 || *n != static_cast<double>(static_cast<int>(*n)))
                        return stage_error("project", "chunks=" + p.at("chunks") + " is not a whole number in 1 … 1000");
                      return {};
                    },
                    run_project});
  stages.push_back({"export",
                    "the document in an interchange format, into export/",
                    {{"format", "", "scannet | scenenn | ply (default: the layout's own; generated: scannet)",
                      {"scannet", "scenenn", "ply"}},
                     {"color_by", "region", "ply: the level the colours show", kColorBy}},
                    false,
                    {},
                    run_export});
  stages.push_back({"render",
                    "thumbnail.png for the contact sheet",
                    {{"color_by", "region", "the level the colours show", kColorBy},
                     {"view", "iso", "iso | top", {"iso", "top"}},
                     {"width", "320", "pixels", {}},
                     {"height", "240", "pixels", {}}},
                    false,
                    [](const StageParameters& p) -> Status {
                      SM_TRY(check_size(p, "width"));
                      return check_size(p, "height");
                    },
                    run_render});
  return stages;
}

std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find(by, start), text.size());
    parts.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

std::string join(const std::vector<std::string>& parts) {
  std::string text;
  for (const auto& p : parts) text += (text.empty() ? "" : ", ") + p;
  return text;
}

std::string known_stages() {
  std::vector<std::string> names;
  for (const auto& s : stage_registry()) names.push_back(s.name);
  return join(names);
}

// Every stage once, in the registry's order, the first one making the document and no other.
Status check_stage_order(const std::vector<std::size_t>& chosen, const std::string& where) {
  const auto& registry = stage_registry();
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const std::string& name = registry[chosen[k]].name;
    if (std::find(chosen.begin(), chosen.begin() + static_cast<std::ptrdiff_t>(k), chosen[k]) != chosen.begin() + static_cast<std::ptrdiff_t>(k))
      return Error(ErrorCode::invalid_argument, "stage '" + name + "' is listed twice", where);
    if (k > 0 && chosen[k] < chosen[k - 1])
      return Error(ErrorCode::invalid_argument,
                   "stage '" + name + "' comes after '" + registry[chosen[k - 1]].name + "'; stages run in the order " +
                       known_stages(), where);
  }
  if (chosen.empty() || !registry[chosen.front()].creates_document)
    return Error(ErrorCode::invalid_argument, "the first stage must make the document (import or reconstruct)", where);
  for (std::size_t k = 1; k < chosen.size(); ++k)
    if (registry[chosen[k]].creates_document)
      return Error(ErrorCode::invalid_argument, "stage '" + registry[chosen[k]].name + "' would replace the document '" +
                                                    registry[chosen.front()].name + "' made: one of them", where);
  return {};
}

Error unknown_parameter(const Stage& stage, const std::string& name, const std::string& where) {
  std::vector<std::string> names;
  for (const auto& q : stage.parameters) names.push_back(q.name);
  return Error(ErrorCode::invalid_argument,
               "stage '" + stage.name + "' has no parameter '" + name + "' (it has: " + (names.empty() ? "none" : join(names)) + ")",
               where);
}

// Each value one of the parameter's choices (when it has some), then the stage's own check.
Status check_parameters(const Stage& stage, const StageParameters& values, const std::string& where) {
  for (const auto& parameter : stage.parameters) {
    const auto value = values.find(parameter.name);
    if (value == values.end()) continue;  // plan_stages fills every default; check_stages reports a missing one
    if (!parameter.choices.empty() &&
        std::find(parameter.choices.begin(), parameter.choices.end(), value->second) == parameter.choices.end())
      return Error(ErrorCode::invalid_argument, parameter.name + "=" + value->second + ": must be one of: " + join(parameter.choices),
                   where + ": stage " + stage.name);
  }
  if (stage.check) SM_TRY(stage.check(values));
  return {};
}

}  // namespace

const std::vector<Stage>& stage_registry() {
  static const std::vector<Stage> stages = make_registry();
  return stages;
}

const Stage* find_stage(std::string_view name) {
  for (const auto& s : stage_registry())
    if (s.name == name) return &s;
  return nullptr;
}

Result<std::vector<format::DatasetStage>> plan_stages(const std::string& list, const std::vector<std::string>& settings,
                                                      const std::string& layout) {
  const auto& registry = stage_registry();
  std::vector<std::size_t> chosen;  // positions in the registry
  for (const auto& name : split(list, ',')) {
    const Stage* stage = find_stage(name);
    if (!stage)
      return Error(ErrorCode::invalid_argument, "unknown stage '" + name + "' (stages: " + known_stages() + ")", "--stages");
    chosen.push_back(static_cast<std::size_t>(stage - registry.data()));
  }
  SM_TRY(check_stage_order(chosen, "--stages"));
  const std::size_t render = static_cast<std::size_t>(find_stage("render") - registry.data());
  if (chosen.back() != render) chosen.push_back(render);  // the contact sheet shows every scene (DS-6)

  std::vector<format::DatasetStage> stages;
  for (const auto at : chosen) {
    format::DatasetStage s{registry[at].name, {}};
    for (const auto& parameter : registry[at].parameters) s.parameters[parameter.name] = parameter.default_value;
    stages.push_back(std::move(s));
  }
  for (const auto& setting : settings) {
    const auto dot = setting.find('.'), eq = setting.find('=');
    if (dot == std::string::npos || eq == std::string::npos || dot > eq)
      return Error(ErrorCode::invalid_argument, "'" + setting + "' is not STAGE.NAME=VALUE", "--param");
    const std::string stage_name = setting.substr(0, dot), name = setting.substr(dot + 1, eq - dot - 1),
                      value = setting.substr(eq + 1);
    auto it = std::find_if(stages.begin(), stages.end(), [&](const auto& s) { return s.name == stage_name; });
    if (it == stages.end())
      return Error(ErrorCode::invalid_argument, "stage '" + stage_name + "' is not in the plan's stages", "--param " + setting);
    const Stage& stage = *find_stage(stage_name);
    if (!stage.parameter(name)) return unknown_parameter(stage, name, "--param " + setting);
    it->parameters[name] = value;
  }
  for (auto& s : stages)
    if (s.name == "export" && s.parameters["format"].empty()) s.parameters["format"] = layout == "scenenn" ? "scenenn" : "scannet";
  for (const auto& s : stages) SM_TRY(check_parameters(*find_stage(s.name), s.parameters, "--param"));
  return stages;
}

Status check_stages(const std::vector<format::DatasetStage>& stages, const std::string& where) {
  const auto& registry = stage_registry();
  std::vector<std::size_t> chosen;
  for (const auto& s : stages) {
    const Stage* stage = find_stage(s.name);
    if (!stage)
      return Error(ErrorCode::unsupported, "stage '" + s.name + "' is unknown to this scenemark (stages: " + known_stages() + ")", where);
    chosen.push_back(static_cast<std::size_t>(stage - registry.data()));
  }
  SM_TRY(check_stage_order(chosen, where));
  if (registry[chosen.back()].name != "render")
    return Error(ErrorCode::invalid_argument, "the last stage is '" + registry[chosen.back()].name +
                                                  "', not render: the contact sheet needs every scene's thumbnail (DS-6)", where);
  for (const auto& s : stages) {
    const Stage& stage = *find_stage(s.name);
    for (const auto& parameter : stage.parameters)
      if (!s.parameters.contains(parameter.name))
        return Error(ErrorCode::invalid_argument, "stage '" + s.name + "' lacks its parameter '" + parameter.name + "'", where);
    for (const auto& [name, value] : s.parameters)
      if (!stage.parameter(name)) return unknown_parameter(stage, name, where);
    SM_TRY(check_parameters(stage, s.parameters, where));
  }
  return {};
}

const StageParameter* Stage::parameter(std::string_view parameter_name) const {
  for (const auto& q : parameters)
    if (q.name == parameter_name) return &q;
  return nullptr;
}

}  // namespace sm::dataset
