#include "format/scenenn_interop.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <sstream>

#include "format/atomic_file.hpp"
#include "format/camera_poses.hpp"
#include "format/label_png.hpp"
#include "format/labelled_ply.hpp"
#include "format/mesh_io.hpp"
#include "format/nyu40_classes.hpp"
#include "format/scannet_interop.hpp"
#include "format/staged_folder.hpp"
#include "format/trajectory.hpp"
#include "format/warning_list.hpp"
#include "ops/scannet_categories.hpp"

namespace sm::format {

namespace {

std::size_t line_at(std::string_view text, std::ptrdiff_t offset) {
  const auto end = text.begin() + std::clamp<std::ptrdiff_t>(offset, 0, static_cast<std::ptrdiff_t>(text.size()));
  return static_cast<std::size_t>(std::count(text.begin(), end, '\n')) + 1;
}

std::string numbers_text(std::initializer_list<double> values) {
  std::string out;
  char buf[32];
  for (const double v : values) {
    std::snprintf(buf, sizeof buf, "%.9g", v);
    out += (out.empty() ? "" : " ") + std::string(buf);
  }
  return out;
}

// Where the annotated scene is: `<id>.xml` and `<id>.ply` of one id.
Result<std::string> find_scene(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return Error(ErrorCode::io, "cannot read the SceneNN folder " + dir.string() + ": " +
                                    (std::filesystem::exists(dir, ec) ? "not a folder" : "no such folder"));
  std::vector<std::string> ids;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().extension() == ".xml" && std::filesystem::exists(dir / (entry.path().stem().string() + ".ply"), ec))
      ids.push_back(entry.path().stem().string());
  if (ec) return Error(ErrorCode::io, "cannot list " + dir.string() + ": " + ec.message());
  if (ids.size() != 1)
    return Error(ErrorCode::not_found, ids.empty() ? "there is no <id>.xml beside an <id>.ply"
                                                   : "there are " + std::to_string(ids.size()) + " <id>.xml / <id>.ply pairs; a folder holds one scene",
                 dir.string());
  return ids.front();
}

// trajectory.log as frames with `camera`, and label/<i>.png (packed object ids) as masks (IO-47).
Status read_scenenn_frames(const std::filesystem::path& dir, const std::optional<model::Intrinsics>& camera,
                           const std::map<std::uint32_t, std::uint32_t>& region_of_object, ImportedAnnotation& a,
                           WarningList& warnings) {
  std::error_code ec;
  const auto log = dir / "trajectory.log";
  if (!std::filesystem::exists(log, ec)) return {};
  if (!camera) {
    warnings.add("frames", log.string() + ": not read into frames: give the camera with --intrinsics or --fx --fy --cx --cy "
                                          "--width --height");
    return {};
  }
  auto trajectory = read_trajectory(log, TrajectoryFormat::redwood);
  if (!trajectory) return trajectory.error();
  for (std::size_t i = 0; i < trajectory->frames.size(); ++i) {
    model::Frame frame;
    frame.intrinsics = *camera;
    frame.camera_to_world = trajectory->frames[i].camera_to_world;
    a.frames.push_back(std::move(frame));
    const auto png = dir / "label" / (std::to_string(i) + ".png");
    if (!std::filesystem::exists(png, ec)) continue;
    auto image = read_packed_label_png(png);
    if (!image) return image.error();
    if (image->width != static_cast<int>(camera->width) || image->height != static_cast<int>(camera->height)) {
      warnings.add("label size", png.string() + ": is " + std::to_string(image->width) + " × " + std::to_string(image->height) +
                                     ", the camera " + std::to_string(camera->width) + " × " + std::to_string(camera->height) +
                                     "; not read");
      continue;
    }
    ImportedMask mask{i, std::vector<std::uint32_t>(image->pixels.size(), ImportedMask::kVoid)};
    std::size_t unknown = 0;
    for (std::size_t p = 0; p < image->pixels.size(); ++p) {
      if (image->pixels[p] == 0) continue;
      const auto region = region_of_object.find(image->pixels[p]);
      if (region == region_of_object.end()) ++unknown;
      else mask.region[p] = region->second;
    }
    if (unknown > 0)
      warnings.add("label without object", png.string() + ": " + std::to_string(unknown) + " pixels name an id no vertex has; read as void");
    a.masks.push_back(std::move(mask));
  }
  return {};
}

}  // namespace

Result<ScenennXml> parse_scenenn_xml(std::string_view text, const std::string& source) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed)
    return Error(ErrorCode::corrupt_data, std::string("not XML: ") + parsed.description(),
                 source + ": line " + std::to_string(line_at(text, parsed.offset)));
  ScenennXml out;
  pugi::xml_node root = doc.child("annotation");
  if (!root) {
    root = doc.document_element();
    out.warnings.push_back(source + ": the root element is <" + std::string(root.name()) + ">, not <annotation>; its <label> children are read");
  }
  struct Seen {
    std::size_t first_line, entry;  // where the id was first, its entry in out.objects now
  };
  std::map<std::uint32_t, Seen> seen;
  std::vector<bool> replaced;                 // per entry: a later element with its id replaced it
  // Labels come in document order, so the line count goes on from the previous label's instead
  // of counting from the start for each (linear in the file, IO-40).
  std::size_t line = 1;
  std::ptrdiff_t counted = 0;
  for (pugi::xml_node label = root.child("label"); label; label = label.next_sibling("label")) {
    const std::ptrdiff_t offset = std::clamp<std::ptrdiff_t>(label.offset_debug(), counted, static_cast<std::ptrdiff_t>(text.size()));
    line += static_cast<std::size_t>(std::count(text.begin() + counted, text.begin() + offset, '\n'));
    counted = offset;
    const std::string where = source + ": line " + std::to_string(line);
    const std::string id_text = label.attribute("id").value();
    std::uint32_t id = 0;
    const auto [end, ec] = std::from_chars(id_text.data(), id_text.data() + id_text.size(), id);
    if (id_text.empty() || ec != std::errc() || end != id_text.data() + id_text.size())
      return Error(ErrorCode::corrupt_data, "the <label> element's id " + in_quotes(id_text) + " is not an unsigned integer", where);
    if (const auto [first, fresh] = seen.emplace(id, Seen{line, out.objects.size()}); !fresh) {
      out.warnings.push_back(where + ": <label id=\"" + id_text + "\"> repeats the id of line " +
                             std::to_string(first->second.first_line) + "; the later element is used");
      replaced[first->second.entry] = true;
      first->second.entry = out.objects.size();
    }
    out.objects.push_back({id, label.attribute("nyu_class").value(), label.attribute("text").value(), line});
    replaced.push_back(false);
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < out.objects.size(); ++i)
    if (!replaced[i]) {
      if (kept != i) out.objects[kept] = std::move(out.objects[i]);  // never a self-move: it may empty the strings
      ++kept;
    }
  out.objects.resize(kept);
  return out;
}

Result<ScenennImport> read_scenenn_scene(const std::filesystem::path& dir, const LabelTable* table,
                                         const std::optional<model::Intrinsics>& camera) {
  auto scene = find_scene(dir);
  if (!scene) return scene.error();
  WarningList warnings;
  ScenennImport out;
  out.scene = *scene;
  const auto ply = dir / (*scene + ".ply");
  const auto xml_path = dir / (*scene + ".xml");

  auto data = read_ply(ply);
  if (!data) return data.error();
  auto mesh = model::Mesh::create(std::move(*data));
  if (!mesh) return mesh.error().within(ply.string());
  out.mesh = *mesh;
  auto vertex_labels = read_ply_vertex_labels(ply);
  if (!vertex_labels) return vertex_labels.error();

  auto text = read_file(xml_path, std::size_t{256} << 20);
  if (!text) return text.error();
  auto xml = parse_scenenn_xml(*text, xml_path.filename().string());
  if (!xml) return xml.error();
  warnings.add_all(xml->warnings);

  // One supervertex and one region per annotation id of the PLY, ids ascending (IO-41): SceneNN
  // keeps no over-segmentation, and splitting a label into its connected parts would invent one.
  std::map<std::uint32_t, model::SupervertexIndex> sv_of_id;
  for (const auto l : *vertex_labels) sv_of_id.emplace(l, 0);
  std::vector<std::int64_t> ids;
  for (auto& [id, sv] : sv_of_id) {
    sv = static_cast<model::SupervertexIndex>(ids.size());
    ids.push_back(id);
  }
  ImportedAnnotation& a = out.annotation;
  a.supervertex_of_vertex.resize(vertex_labels->size());
  for (std::size_t v = 0; v < vertex_labels->size(); ++v) a.supervertex_of_vertex[v] = sv_of_id[(*vertex_labels)[v]];

  std::map<std::uint32_t, const ScenennObject*> object_of;
  for (const auto& o : xml->objects) {
    object_of[o.id] = &o;
    if (!sv_of_id.contains(o.id))
      warnings.add("object without vertices", xml_path.filename().string() + ": line " + std::to_string(o.line) + ": <label id=\"" +
                                                  std::to_string(o.id) + "\"> (" + in_quotes(o.text) + ") has no vertex in " +
                                                  ply.filename().string() + "; dropped");
  }
  std::map<std::string, std::size_t> label_index;
  std::map<std::uint32_t, std::uint32_t> region_of_object;  // for the 2D labels
  for (const auto& [id, sv] : sv_of_id) {
    if (id != 0) region_of_object[id] = static_cast<std::uint32_t>(a.regions.size());
    ImportedRegion region;
    region.supervertices = {sv};
    const auto it = object_of.find(id);
    if (it == object_of.end()) {
      if (id != 0)
        warnings.add("label without object", ply.filename().string() + ": vertex label " + std::to_string(id) + " has no <label> in " +
                                                 xml_path.filename().string() + "; imported as an unlabelled region");
      a.regions.push_back(std::move(region));
      continue;
    }
    const ScenennObject& o = *it->second;
    const std::string where = xml_path.filename().string() + ": line " + std::to_string(o.line);
    std::optional<int> nyu40;
    if (!o.nyu_class.empty()) {
      const auto match = nyu40_class_of(o.nyu_class);
      if (!match.id) warnings.add("nyu_class", where + ": nyu_class " + in_quotes(o.nyu_class) + " is no NYU40 class; kept without one");
      else if (match.remapped)
        warnings.add("nyu_class", where + ": nyu_class " + in_quotes(o.nyu_class) + " read as the NYU40 class " +
                                      in_quotes(std::string(match.canonical)));
      nyu40 = match.id;
    }
    const std::string name = !o.text.empty() ? o.text : o.nyu_class;
    if (name.empty()) {
      warnings.add("empty label", where + ": <label id=\"" + std::to_string(o.id) + "\"> has neither text nor nyu_class; unlabelled");
      a.regions.push_back(std::move(region));
      continue;
    }
    auto [slot, fresh] = label_index.emplace(name, a.labels.size());
    if (fresh) {
      std::optional<int> scannet;
      if (table) {
        if (const auto* row = table->find(name)) scannet = row->scannet_id;
      } else if (const auto c = ops::scannet_category(name)) {
        scannet = c->scannet_id;
      }
      a.labels.push_back({name, nyu40, scannet});
    } else if (a.labels[slot->second].nyu40_id != nyu40) {
      warnings.add("nyu_class", where + ": " + in_quotes(name) + " has another nyu_class than an earlier object of that text; "
                                        "the first is kept");
    }
    region.label = slot->second;
    a.regions.push_back(std::move(region));
  }
  a.metadata.emplace_back("source", "SceneNN " + *scene);
  a.metadata.emplace_back(kSceneIdKey, *scene);

  SM_TRY(read_scenenn_frames(dir, camera, region_of_object, a, warnings));
  out.warnings = warnings.take();
  return out;
}

OrientedBox oriented_box(const std::vector<Eigen::Vector3d>& points) {
  OrientedBox box;
  if (points.empty()) return box;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Matrix3d axes = solver.eigenvectors().rowwise().reverse();  // largest extent first
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d local = axes.transpose() * (p - mean);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  box.centre = mean + axes * (0.5 * (lo + hi));
  box.dimensions = hi - lo;
  const Eigen::Quaterniond q(axes);
  box.quaternion_xyzw = {q.x(), q.y(), q.z(), q.w()};
  return box;
}

Result<ScenennExportReport> write_scenenn_scene(const std::filesystem::path& dir, const model::Document& doc,
                                                const ScenennExportOptions& options) {
  if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document has no regions to write as SceneNN objects (segment it first)");
  ScenennExportReport report;
  const auto it = doc.metadata().find(kSceneIdKey);
  report.scene = !options.scene.empty() ? options.scene : it != doc.metadata().end() ? it->second : "scene";
  if (report.scene.empty() || report.scene.find('/') != std::string::npos || report.scene.starts_with("."))
    return Error(ErrorCode::invalid_argument, "the scene id " + in_quotes(report.scene) + " cannot name files");

  // Labelled regions become objects 1 … n, ordered by their smallest vertex; everything else
  // is annotation id 0 (IO-43).
  const auto& seg = *doc.segmentation();
  std::vector<std::pair<model::VertexIndex, model::RegionId>> labelled;
  for (const auto& [id, entry] : doc.regions()) {
    if (entry.annotation.label == model::LabelId::none || entry.supervertices.empty()) continue;
    model::VertexIndex first = 0xFFFFFFFFu;
    for (const auto s : entry.supervertices) first = std::min(first, seg.vertices_of(s).front());
    labelled.emplace_back(first, id);
  }
  std::sort(labelled.begin(), labelled.end());
  std::map<model::RegionId, std::uint32_t> object_of;
  for (std::size_t i = 0; i < labelled.size(); ++i) object_of[labelled[i].second] = static_cast<std::uint32_t>(i + 1);
  report.objects = labelled.size();

  const std::size_t nv = doc.mesh().vertex_count();
  std::vector<std::uint32_t> vertex_labels(nv, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto o = object_of.find(doc.region_of_vertex(static_cast<model::VertexIndex>(v)));
    if (o != object_of.end()) vertex_labels[v] = o->second;
  }
  std::vector<model::Rgb8> colors(doc.mesh().colors().begin(), doc.mesh().colors().end());
  if (colors.empty()) colors.assign(nv, model::Rgb8{128, 128, 128});

  pugi::xml_document xml;
  pugi::xml_node root = xml.append_child("annotation");
  const auto positions = doc.mesh().positions();
  for (const auto& [first, region] : labelled) {
    const auto* label = doc.label(doc.region(region)->annotation.label);
    std::vector<Eigen::Vector3d> points;
    for (const auto v : doc.vertices_of(region)) points.push_back(positions[v].cast<double>());
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const OrientedBox box = oriented_box(points);
    pugi::xml_node node = root.append_child("label");
    node.append_attribute("id") = object_of[region];
    node.append_attribute("nyu_class") = std::string(nyu40_class_name(label->nyu40_id.value_or(0))).c_str();
    node.append_attribute("text") = label->name.c_str();
    // aabbox: min x y z, max x y z (SceneNN's consumers disagree on the layout; this is ours, IO-44).
    node.append_attribute("aabbox") = numbers_text({lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()}).c_str();
    const auto& c = box.centre;
    const auto& d = box.dimensions;
    const auto& q = box.quaternion_xyzw;
    node.append_attribute("obbox") = numbers_text({c.x(), c.y(), c.z(), d.x(), d.y(), d.z(), q[0], q[1], q[2], q[3]}).c_str();
  }
  std::ostringstream xml_text;
  xml.save(xml_text, "  ");

  Status written = write_folder_atomically(dir, options.overwrite, [&](const std::filesystem::path& out) -> Status {
    LabelledPlyOptions ply;
    ply.label_type = PlyLabelType::uint32;
    ply.alpha = false;
    SM_TRY(write_labelled_ply(out / (report.scene + ".ply"), doc.mesh(), colors, vertex_labels, ply));
    const std::string text = xml_text.str();
    SM_TRY(write_atomically(out / (report.scene + ".xml"), [&](int fd) {
      return write_all(fd, std::as_bytes(std::span(text.data(), text.size())), (out / (report.scene + ".xml")).string());
    }));
    if (!doc.frames().empty()) {
      std::vector<Eigen::Matrix4d> poses;
      for (const auto& f : doc.frames()) poses.push_back(f.camera_to_world);
      SM_TRY(write_trajectory_log(out / "trajectory.log", poses));
      report.frames = poses.size();
    }
    if (doc.masks().empty()) return {};
    // label/<i>.png: the object id of each pixel, packed into B G R A (IO-45).
    std::filesystem::create_directories(out / "label");
    for (const auto& [frame, mask] : doc.masks()) {
      LabelImage image{static_cast<int>(mask.width()), static_cast<int>(mask.height()), {}};
      const auto pixels = mask.to_pixels();
      image.pixels.resize(pixels.size(), 0);
      for (std::size_t p = 0; p < pixels.size(); ++p) {
        const auto o = object_of.find(pixels[p]);
        if (o != object_of.end()) image.pixels[p] = o->second;
      }
      SM_TRY(write_packed_label_png(out / "label" / (std::to_string(*doc.frame_position(frame)) + ".png"), image));
      ++report.masks;
    }
    return {};
  });
  if (!written) return written.error();
  return report;
}

}  // namespace sm::format
