#include "python/document_view.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>

#include "format/command_run.hpp"
#include "ops/region_table.hpp"
#include "ops/vertex_colors.hpp"
#include "python/arrays.hpp"
#include "python/errors.hpp"

namespace py = pybind11;

namespace sm::python {

namespace {

// The tables' rows, each with its position: the dense index the per-vertex arrays use.
struct RegionRow {
  std::size_t index = 0;
  ops::RegionRow row;
  std::optional<std::size_t> label_index;
};
struct LabelRow {
  std::size_t index = 0;
  model::Label label;
};
struct FrameRow {
  std::size_t index = 0;
  model::Frame frame;
  std::filesystem::path folder;
  bool has_mask = false;
};

std::string hex(std::uint64_t id) { return model::id_to_hex(id); }

// Dense position of `id` in `sorted` (−1 when absent).
template <typename Id>
std::int32_t position_of(const std::vector<Id>& sorted, Id id) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), id);
  return it != sorted.end() && *it == id ? static_cast<std::int32_t>(it - sorted.begin()) : -1;
}

std::vector<model::LabelId> label_ids(const model::Document& doc) {
  std::vector<model::LabelId> ids;
  ids.reserve(doc.labels().size());
  for (const auto& [id, label] : doc.labels()) ids.push_back(id);
  return ids;
}

// Per-vertex values from per-supervertex ones (−1 everywhere when unsegmented).
py::array per_vertex(const model::Document& doc, const std::vector<std::int32_t>& of_supervertex) {
  std::vector<std::int32_t> out(doc.mesh().vertex_count(), -1);
  if (doc.is_segmented()) {
    const auto sv = doc.segmentation()->supervertex_of_vertex();
    for (std::size_t v = 0; v < out.size(); ++v) out[v] = of_supervertex[sv[v]];
  }
  const std::size_t n = out.size();
  return adopt(std::move(out), n);
}

std::vector<std::int32_t> region_index_of_supervertex(const model::Document& doc) {
  const auto ids = doc.region_ids_sorted();
  std::vector<std::int32_t> out(doc.supervertex_count());
  for (std::size_t s = 0; s < out.size(); ++s) out[s] = position_of(ids, doc.region_of(static_cast<model::SupervertexIndex>(s)));
  return out;
}

std::vector<std::int32_t> label_index_of_supervertex(const model::Document& doc) {
  const auto ids = label_ids(doc);
  std::vector<std::int32_t> out(doc.supervertex_count());
  for (std::size_t s = 0; s < out.size(); ++s) {
    const auto* region = doc.region(doc.region_of(static_cast<model::SupervertexIndex>(s)));
    out[s] = region ? position_of(ids, region->annotation.label) : -1;
  }
  return out;
}

py::array matrix4(const Eigen::Matrix4d& m) {
  py::array_t<double> out({4, 4});
  auto w = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) w(r, c) = m(r, c);
  return out;
}

py::object utc_time(std::int64_t ms) {
  py::module_ datetime = py::module_::import("datetime");
  return datetime.attr("datetime").attr("fromtimestamp")(static_cast<double>(ms) / 1000.0,
                                                         datetime.attr("timezone").attr("utc"));
}

std::vector<RegionRow> region_table(const model::Document& doc) {
  const auto ids = label_ids(doc);
  std::vector<RegionRow> out;
  std::size_t i = 0;
  for (auto& row : ops::region_rows(doc)) {
    const auto label = doc.region(row.id)->annotation.label;
    const std::int32_t li = label == model::LabelId::none ? -1 : position_of(ids, label);
    out.push_back({i++, std::move(row), li < 0 ? std::nullopt : std::optional<std::size_t>(li)});
  }
  return out;
}

py::object mask_of(const DocumentView& d, std::size_t position) {
  const auto& doc = d.doc();
  if (position >= doc.frames().size())
    raise(Error(ErrorCode::out_of_range, "frame " + std::to_string(position) + " of " + std::to_string(doc.frames().size())));
  const model::Mask* mask = doc.mask(doc.frames()[position].id);
  if (!mask) return py::none();
  const auto ids = doc.region_ids_sorted();
  const auto pixels = mask->to_pixels();
  std::vector<std::int32_t> out(pixels.size());
  // Masks hold region ids; a run of one id (most pixels) needs one lookup.
  model::RegionId last = model::RegionId::none;
  std::int32_t last_index = -1;
  for (std::size_t p = 0; p < pixels.size(); ++p) {
    if (pixels[p] != last) last = pixels[p], last_index = last == model::RegionId::none ? -1 : position_of(ids, last);
    out[p] = last_index;
  }
  return adopt(std::move(out), mask->height(), mask->width());
}

}  // namespace

format::DocumentStore& DocumentView::store() const {
  if (!store_) raise_usage("the document is closed");
  if (busy_) raise_usage("the document is busy with a command of another thread");
  return *store_;
}

ChangeRow change_row(const format::DocumentStore& store, const ops::Change& change) {
  const auto& changes = store.history().changes();
  return {ops::summarize(change, static_cast<std::size_t>(&change - changes.data()))};
}

void DocumentView::close() {
  store_.reset();
  region_cache_.reset();
  label_cache_.reset();
}

py::array DocumentView::region_of_vertex() const {
  const std::size_t version = store().history().version();
  if (!region_cache_ || region_cache_->version != version)
    region_cache_ = Cached{version, per_vertex(doc(), region_index_of_supervertex(doc()))};
  return region_cache_->array;
}

py::array DocumentView::label_of_vertex() const {
  const std::size_t version = store().history().version();
  if (!label_cache_ || label_cache_->version != version)
    label_cache_ = Cached{version, per_vertex(doc(), label_index_of_supervertex(doc()))};
  return label_cache_->array;
}

std::shared_ptr<format::DocumentStore> open_store(const std::filesystem::path& path, format::OpenMode mode) {
  std::optional<Result<format::DocumentStore>> opened;
  {
    py::gil_scoped_release release;
    opened.emplace(format::DocumentStore::open(path, mode));
  }
  if (!*opened) raise(opened->error());
  return std::make_shared<format::DocumentStore>(std::move(**opened));
}

void register_document(py::module_& m) {
  py::class_<model::Intrinsics>(m, "Intrinsics", "Pinhole intrinsics of a frame's colour image, in pixels.")
      .def_readonly("fx", &model::Intrinsics::fx)
      .def_readonly("fy", &model::Intrinsics::fy)
      .def_readonly("cx", &model::Intrinsics::cx)
      .def_readonly("cy", &model::Intrinsics::cy)
      .def_readonly("width", &model::Intrinsics::width)
      .def_readonly("height", &model::Intrinsics::height)
      .def_property_readonly(
          "matrix",
          [](const model::Intrinsics& k) {
            py::array_t<double> out({3, 3});
            auto w = out.mutable_unchecked<2>();
            const double values[3][3] = {{k.fx, 0, k.cx}, {0, k.fy, k.cy}, {0, 0, 1}};
            for (int r = 0; r < 3; ++r)
              for (int c = 0; c < 3; ++c) w(r, c) = values[r][c];
            return out;
          },
          "The 3×3 camera matrix K.")
      .def("__repr__", [](const model::Intrinsics& k) {
        return "Intrinsics(fx=" + std::to_string(k.fx) + ", fy=" + std::to_string(k.fy) + ", cx=" + std::to_string(k.cx) +
               ", cy=" + std::to_string(k.cy) + ", width=" + std::to_string(k.width) + ", height=" + std::to_string(k.height) + ")";
      });

  py::class_<RegionRow>(m, "Region", "A region: a group of supervertices, the unit annotators label.")
      .def_readonly("index", &RegionRow::index, "Position in Document.regions: the value Document.region holds")
      .def_property_readonly("id", [](const RegionRow& r) { return raw(r.row.id); }, "64-bit region id")
      .def_property_readonly("hex", [](const RegionRow& r) { return hex(raw(r.row.id)); }, "The id as `scenemark regions` prints it")
      .def_property_readonly("supervertices", [](const RegionRow& r) { return r.row.supervertices; }, "Number of supervertices")
      .def_property_readonly("vertices", [](const RegionRow& r) { return r.row.vertices; }, "Number of vertices")
      .def_property_readonly("label", [](const RegionRow& r) -> py::object {
        return r.row.label.empty() ? py::object(py::none()) : py::str(r.row.label);
      }, "The label's name, or None")
      .def_readonly("label_index", &RegionRow::label_index, "Position of its label in Document.labels, or None")
      .def_property_readonly("note", [](const RegionRow& r) { return r.row.note; })
      .def_property_readonly("bounds", [](const RegionRow& r) -> py::object {
        if (r.row.bounds.isEmpty()) return py::none();
        const auto& lo = r.row.bounds.min();
        const auto& hi = r.row.bounds.max();
        return py::make_tuple(py::make_tuple(lo.x(), lo.y(), lo.z()), py::make_tuple(hi.x(), hi.y(), hi.z()));
      }, "((min x, y, z), (max x, y, z)) of its vertices, metres")
      .def("__repr__", [](const RegionRow& r) {
        return "Region(" + hex(raw(r.row.id)) + ", " + std::to_string(r.row.supervertices) + " supervertices, label=" +
               (r.row.label.empty() ? "None" : "'" + r.row.label + "'") + ")";
      });

  py::class_<LabelRow>(m, "Label", "A semantic label (object type) that regions carry.")
      .def_readonly("index", &LabelRow::index, "Position in Document.labels: the value Document.label holds")
      .def_property_readonly("id", [](const LabelRow& l) { return raw(l.label.id); })
      .def_property_readonly("hex", [](const LabelRow& l) { return hex(raw(l.label.id)); })
      .def_property_readonly("name", [](const LabelRow& l) { return l.label.name; })
      .def_property_readonly("nyu40", [](const LabelRow& l) { return l.label.nyu40_id; }, "NYU40 class id, or None")
      .def_property_readonly("scannet", [](const LabelRow& l) { return l.label.scannet_id; }, "ScanNet label-map id, or None")
      .def_property_readonly("color", [](const LabelRow& l) { return py::make_tuple(l.label.color[0], l.label.color[1], l.label.color[2]); },
                             "(r, g, b), 0 … 255")
      .def("__repr__", [](const LabelRow& l) { return "Label('" + l.label.name + "', " + hex(raw(l.label.id)) + ")"; });

  py::class_<FrameRow>(m, "Frame", "An input RGB-D frame: its camera and where its images are.")
      .def_readonly("index", &FrameRow::index, "Position in capture order (Document.mask takes it)")
      .def_property_readonly("id", [](const FrameRow& f) { return raw(f.frame.id); })
      .def_property_readonly("intrinsics", [](const FrameRow& f) { return f.frame.intrinsics; })
      .def_property_readonly("pose", [](const FrameRow& f) { return matrix4(f.frame.camera_to_world); },
                             "4×4 camera-to-world transform (x right, y down, z forward)")
      .def_property_readonly("color_image", [](const FrameRow& f) { return f.frame.color_image; }, "As stored: relative to the document's folder")
      .def_property_readonly("depth_image", [](const FrameRow& f) { return f.frame.depth_image; }, "As stored: relative to the document's folder")
      .def_property_readonly("color_path", [](const FrameRow& f) -> py::object {
        return f.frame.color_image.empty() ? py::object(py::none()) : py::str((f.folder / f.frame.color_image).string());
      }, "The colour image's path, or None")
      .def_property_readonly("depth_path", [](const FrameRow& f) -> py::object {
        return f.frame.depth_image.empty() ? py::object(py::none()) : py::str((f.folder / f.frame.depth_image).string());
      }, "The depth image's path (16-bit millimetres), or None")
      .def_property_readonly("timestamp", [](const FrameRow& f) { return f.frame.timestamp; })
      .def_readonly("has_mask", &FrameRow::has_mask)
      .def("__repr__", [](const FrameRow& f) { return "Frame(" + std::to_string(f.index) + ", '" + f.frame.color_image + "')"; });

  py::class_<ChangeRow>(m, "Change", "One change of the history: one undo step, one log record.")
      .def_property_readonly("index", [](const ChangeRow& c) { return c.summary.index; })
      .def_property_readonly("id", [](const ChangeRow& c) { return c.summary.id; })
      .def_property_readonly("parent", [](const ChangeRow& c) { return c.summary.parent; })
      .def_property_readonly("author", [](const ChangeRow& c) { return c.summary.author; })
      .def_property_readonly("time_ms", [](const ChangeRow& c) { return c.summary.time_ms; }, "Milliseconds since 1970 (UTC)")
      .def_property_readonly("time", [](const ChangeRow& c) { return utc_time(c.summary.time_ms); }, "datetime, UTC")
      .def_property_readonly("title", [](const ChangeRow& c) { return c.summary.title; })
      .def_property_readonly("gesture", [](const ChangeRow& c) { return c.summary.gesture; })
      .def_property_readonly("undoes", [](const ChangeRow& c) { return c.summary.undoes; }, "How many changes it undoes (0: ordinary)")
      .def_property_readonly("ops", [](const ChangeRow& c) { return c.summary.ops; }, "Op name → count")
      .def("__repr__", [](const ChangeRow& c) { return "Change(" + std::to_string(c.summary.index) + ", '" + c.summary.title + "')"; });

  py::class_<DocumentView, std::shared_ptr<DocumentView>> doc(m, "Document", R"(A stored document, read-only.

Arrays are numpy views over the document's own memory (no copy), read-only; each keeps what it
views alive. Dense indices: Document.region[v] is a position in Document.regions,
Document.label[v] a position in Document.labels, −1 for none.)");
  doc.def_property_readonly("path", [](const DocumentView& d) { return d.store().path().string(); })
      .def_property_readonly("closed", &DocumentView::closed)
      .def("close", &DocumentView::close, "Lets go of the document (arrays taken stay valid).")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](DocumentView& d, py::args) { d.close(); })
      .def_property_readonly("vertex_count", [](const DocumentView& d) { return d.doc().mesh().vertex_count(); })
      .def_property_readonly("face_count", [](const DocumentView& d) { return d.doc().mesh().face_count(); })
      .def_property_readonly("supervertex_count", [](const DocumentView& d) { return d.doc().supervertex_count(); })
      .def_property_readonly("is_segmented", [](const DocumentView& d) { return d.doc().is_segmented(); })
      .def_property_readonly("positions", [](const DocumentView& d) {
        const auto& mesh = d.doc().mesh_ptr();
        return view(mesh, mesh->positions().data()->data(), mesh->vertex_count(), 3);
      }, "V×3 float32 vertex positions, metres (a view)")
      .def_property_readonly("faces", [](const DocumentView& d) {
        const auto& mesh = d.doc().mesh_ptr();
        return view(mesh, mesh->faces().data()->data(), mesh->face_count(), 3);
      }, "F×3 uint32 vertex indices, counter-clockwise seen from outside (a view)")
      .def_property_readonly("colors", [](const DocumentView& d) -> py::object {
        const auto& mesh = d.doc().mesh_ptr();
        if (!mesh->has_colors()) return py::none();
        return view(mesh, mesh->colors().data()->data(), mesh->vertex_count(), 3);
      }, "V×3 uint8 vertex colours (a view), or None when the mesh has none")
      .def_property_readonly("normals", [](const DocumentView& d) -> py::object {
        const auto& mesh = d.doc().mesh_ptr();
        if (!mesh->has_normals()) return py::none();
        return view(mesh, mesh->normals().data()->data(), mesh->vertex_count(), 3);
      }, "V×3 float32 vertex normals (a view), or None")
      .def_property_readonly("supervertex", [](const DocumentView& d) -> py::object {
        const auto& seg = d.doc().segmentation();
        if (!seg) return py::none();
        return view(seg, seg->supervertex_of_vertex().data(), seg->vertex_count());
      }, "V uint32: each vertex's supervertex (a view), or None when unsegmented")
      .def_property_readonly("region", &DocumentView::region_of_vertex,
                             "V int32: each vertex's region as a position in Document.regions (−1: unsegmented)")
      .def_property_readonly("label", &DocumentView::label_of_vertex,
                             "V int32: each vertex's label as a position in Document.labels (−1: none)")
      .def_property_readonly("vertex_labels", &DocumentView::label_of_vertex,
                             "The same as Document.label (in an EditSession, label is the command)")
      .def_property_readonly("regions", [](const DocumentView& d) { return region_table(d.doc()); },
                             "The regions, ascending by id")
      .def_property_readonly("labels", [](const DocumentView& d) {
        std::vector<LabelRow> out;
        for (const auto& [id, label] : d.doc().labels()) out.push_back({out.size(), label});
        return out;
      }, "The labels, ascending by id")
      .def_property_readonly("frames", [](const DocumentView& d) {
        std::vector<FrameRow> out;
        const auto folder = format::document_folder(d.store().path());
        for (const auto& f : d.doc().frames()) out.push_back({out.size(), f, folder, d.doc().mask(f.id) != nullptr});
        return out;
      }, "The frames, in capture order")
      .def("vertex_colors", [](const DocumentView& d, const std::string& color_by) {
        const auto by = ops::parse_color_by(color_by);
        if (!by) raise_usage("color_by: \"" + color_by + "\" is not rgb, supervertex, region or label");
        auto colors = std::make_shared<const std::vector<model::Rgb8>>(ops::vertex_colors(d.doc(), *by));
        return view(colors, colors->data()->data(), colors->size(), 3);
      }, py::arg("color_by") = "rgb",
           "V×3 uint8 colours showing one level (rgb, supervertex, region, label), as `export ply --color-by` writes them")
      .def("mask", &mask_of, py::arg("frame"),
           "Frame `frame`'s 2D mask as an H×W int32 array of positions in Document.regions (−1: void), or None")
      .def_property_readonly("history", [](const DocumentView& d) {
        std::vector<ChangeRow> out;
        const auto& changes = d.store().history().changes();
        for (std::size_t i = 0; i < changes.size(); ++i) out.push_back({ops::summarize(changes[i], i)});
        return out;
      }, "The changes, oldest first (as `scenemark log` lists them)")
      .def_property_readonly("metadata", [](const DocumentView& d) { return d.doc().metadata(); })
      .def_property_readonly("content_hash", [](const DocumentView& d) { return hex(d.doc().content_hash()); },
                             "The hash over the canonical state, as `scenemark info` prints it")
      .def_property_readonly("can_undo", [](const DocumentView& d) { return d.store().history().can_undo(); })
      .def_property_readonly("can_redo", [](const DocumentView& d) { return d.store().history().can_redo(); })
      .def("__repr__", [](const DocumentView& d) {
        if (d.closed()) return std::string("<scenemark.Document (closed)>");
        return "<scenemark.Document " + d.store().path().string() + ": " + std::to_string(d.doc().mesh().vertex_count()) +
               " vertices, " + std::to_string(d.doc().region_count()) + " regions, " +
               std::to_string(d.store().history().changes().size()) + " changes>";
      });

  m.def("open", [](const std::filesystem::path& path) { return std::make_shared<DocumentView>(open_store(path, format::OpenMode::read)); },
        py::arg("path"), "Opens a document read-only (its journal replayed; no lock taken).");
}

}  // namespace sm::python
