#include "python/edit_session.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "format/command_run.hpp"
#include "python/errors.hpp"

namespace py = pybind11;

namespace sm::python {

namespace {

// What an editing command did: the line the CLI prints, and the change (None: already so).
struct Outcome {
  std::string said;
  std::optional<ChangeRow> change;
};

using Vertices = std::optional<std::vector<model::VertexIndex>>;
using Points = std::optional<std::vector<std::array<float, 3>>>;
using Pixels = std::optional<std::vector<std::array<float, 2>>>;

// The stroke of the vertices=, points= or screen= keyword (at most one), as the CLI's
// --vertices, --points and --screen (with --view and --size).
std::optional<ops::Stroke> stroke_of(const Vertices& vertices, const Points& points, const Pixels& screen,
                                     const std::string& view, std::pair<int, int> size) {
  if (int(vertices.has_value()) + int(points.has_value()) + int(screen.has_value()) > 1)
    raise_usage("give one stroke: vertices=, points= or screen=");
  if (vertices) return ops::Stroke{ops::VertexStroke{*vertices}};
  if (points) {
    ops::PointStroke s;
    for (const auto& p : *points) s.points.emplace_back(p[0], p[1], p[2]);
    return ops::Stroke{s};
  }
  if (screen) {
    ops::ScreenStroke s;
    s.view = value_or_raise(ops::RenderView::parse(view));
    s.width = size.first, s.height = size.second;
    for (const auto& p : *screen) s.points.emplace_back(p[0], p[1]);
    return ops::Stroke{s};
  }
  return std::nullopt;
}

std::vector<ops::RegionId> region_ids(const std::vector<std::uint64_t>& ids) {
  std::vector<ops::RegionId> out;
  for (const auto id : ids) out.push_back(ops::RegionId{id});
  return out;
}

class EditSession : public DocumentView {
 public:
  EditSession(std::shared_ptr<format::DocumentStore> store, std::string author)
      : DocumentView(std::move(store)), author_(std::move(author)) {}

  // Runs `work(store)` with the GIL released and the session marked busy.
  template <typename Work>
  auto without_gil(Work&& work) {
    format::DocumentStore& s = store();
    busy_ = true;
    struct Unbusy {
      bool& flag;
      ~Unbusy() { flag = false; }
    } unbusy{busy_};
    py::gil_scoped_release release;
    return work(s);
  }

  Outcome run(const ops::EditCommand& command) {
    auto done = without_gil([&](format::DocumentStore& s) {
      return format::run_command(s, format::change_meta(author_, ""), command);
    });
    if (!done) raise(done.error());
    Outcome out{done->said, std::nullopt};
    if (done->change) out.change = change_row(store(), *done->change);
    return out;
  }

  Outcome step(bool undo) {
    auto done = without_gil([&](format::DocumentStore& s) {
      const auto meta = format::change_meta(author_, "");
      return undo ? s.undo(meta) : s.redo(meta);
    });
    if (!done) raise(done.error());
    return {(*done)->title, change_row(store(), **done)};
  }

  std::size_t apply_oplog(const std::filesystem::path& path) {
    auto applied = without_gil([&](format::DocumentStore& s) -> Result<std::size_t> {
      auto changes = format::read_oplog_file(path.string());
      if (!changes) return changes.error();
      return format::apply_oplog(s, std::move(*changes), format::change_meta(author_, ""), path.string());
    });
    return value_or_raise(std::move(applied));
  }

  void save() {
    check(without_gil([](format::DocumentStore& s) { return s.save(); }));
  }

  void close() override {
    if (closed()) return;
    Status finished = without_gil([](format::DocumentStore& s) { return format::finish_command(s); });
    DocumentView::close();  // the lock goes with the store, even when the save failed
    check(finished);
  }

  const std::string& author() const { return author_; }

 private:
  std::string author_;
};

}  // namespace

void register_edit_session(py::module_& m) {
  py::class_<Outcome>(m, "Outcome", "What an editing command did.")
      .def_readonly("said", &Outcome::said, "The line the CLI prints for the same command")
      .def_readonly("change", &Outcome::change, "The change it recorded, or None when the document was already so")
      .def("__repr__", [](const Outcome& o) { return "Outcome('" + o.said + "')"; });

  py::class_<EditSession, DocumentView, std::shared_ptr<EditSession>> session(m, "EditSession", R"(An editing session on a stored document.

Every method is one command of the CLI and records one change, journaled before it returns, so
a crash loses nothing. Leaving the `with` block (or close()) ends the session as a CLI command
ends: the journal is folded into the file, a whole file again (CLI-20), and the writer's
lock is released. The read-only API of Document shows the state as it moves on; the per-vertex
label array is vertex_labels here, label being the command.)");
  session.def_property_readonly("author", &EditSession::author)
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](EditSession& s, py::args) { s.close(); })
      .def("close", &EditSession::close, "Ends the session (as leaving the with block does).")
      .def(
          "merge",
          [](EditSession& s, std::optional<std::vector<std::uint64_t>> regions, Vertices vertices, Points points,
             Pixels screen, const std::string& view, std::pair<int, int> size) {
            ops::RegionChoice choice{region_ids(regions.value_or(std::vector<std::uint64_t>{})),
                                     stroke_of(vertices, points, screen, view, size), {}};
            if (choice.regions.empty() && !choice.stroke) raise_usage("merge needs regions= or a stroke");
            return s.run(ops::merge_command(std::move(choice)));
          },
          py::arg("regions") = py::none(), py::kw_only(), py::arg("vertices") = py::none(), py::arg("points") = py::none(),
          py::arg("screen") = py::none(), py::arg("view") = "iso", py::arg("size") = std::pair<int, int>(1280, 960),
          "Merges the regions (ids) or those under a stroke into one (`scenemark merge`, REF-10).")
      .def(
          "extract",
          [](EditSession& s, std::optional<std::vector<model::SupervertexIndex>> supervertices, Vertices vertices,
             Points points, Pixels screen, const std::string& view, std::pair<int, int> size) {
            auto stroke = stroke_of(vertices, points, screen, view, size);
            if (!supervertices && !stroke) raise_usage("extract needs supervertices= or a stroke");
            return s.run(ops::extract_command(supervertices.value_or(std::vector<model::SupervertexIndex>{}), stroke));
          },
          py::arg("supervertices") = py::none(), py::kw_only(), py::arg("vertices") = py::none(),
          py::arg("points") = py::none(), py::arg("screen") = py::none(), py::arg("view") = "iso",
          py::arg("size") = std::pair<int, int>(1280, 960),
          "Takes the supervertices (or those under a stroke) out of their region (`scenemark extract`, REF-11).")
      .def(
          "split",
          [](EditSession& s, std::optional<std::pair<model::SupervertexIndex, model::SupervertexIndex>> supervertices,
             Vertices vertices, Points points, Pixels screen, const std::string& view, std::pair<int, int> size,
             double gamma) {
            auto stroke = stroke_of(vertices, points, screen, view, size);
            if (!supervertices && !stroke) raise_usage("split needs supervertices=(a, b) or a stroke");
            return s.run(ops::split_command(supervertices, stroke, gamma));
          },
          py::arg("supervertices") = py::none(), py::kw_only(), py::arg("vertices") = py::none(),
          py::arg("points") = py::none(), py::arg("screen") = py::none(), py::arg("view") = "iso",
          py::arg("size") = std::pair<int, int>(1280, 960), py::arg("gamma") = 0.05,
          "Splits a region so that the stroke's ends (or the two supervertices) land in different regions "
          "(`scenemark split`, REF-12).")
      .def(
          "create_label",
          [](EditSession& s, const std::string& name, std::optional<std::array<std::uint8_t, 3>> color,
             std::optional<int> nyu40, std::optional<int> scannet) {
            ops::LabelSpec spec{name, std::nullopt, nyu40, scannet};
            if (color) spec.color = model::Rgb8{(*color)[0], (*color)[1], (*color)[2]};
            return s.run(ops::create_label_command(std::move(spec)));
          },
          py::arg("name"), py::kw_only(), py::arg("color") = py::none(), py::arg("nyu40") = py::none(),
          py::arg("scannet") = py::none(),
          "Creates a label; color (r, g, b) defaults to the NYU40 palette, else one from the name "
          "(`scenemark labels create`, REF-30, REF-31).")
      .def("undo", [](EditSession& s) { return s.step(true); }, "Undoes the last change, recorded as a new change (`scenemark undo`).")
      .def("redo", [](EditSession& s) { return s.step(false); }, "Redoes the last undone change (`scenemark redo`).")
      .def("apply_oplog", &EditSession::apply_oplog, py::arg("path"),
           "Commits the changes of a JSON-lines op log, all or none; returns how many (`scenemark apply`).")
      .def("save", &EditSession::save, "Folds the journal into the file now (`scenemark save`).");
  // `label` is the command here; it shadows Document.label, the per-vertex array (which an edit
  // session shows as vertex_labels).
  session.attr("label") = py::cpp_function(
      [](EditSession& s, std::optional<std::string> label, std::optional<std::vector<std::uint64_t>> regions,
             std::optional<std::string> note, bool clear, Vertices vertices, Points points, Pixels screen,
             const std::string& view, std::pair<int, int> size) {
            ops::RegionChoice choice{region_ids(regions.value_or(std::vector<std::uint64_t>{})),
                                     stroke_of(vertices, points, screen, view, size), {}};
            if (choice.regions.empty() && !choice.stroke) raise_usage("label needs regions= or a stroke");
            return s.run(ops::label_command(std::move(choice), label.value_or(""), std::move(note), clear));
          },
          py::name("label"), py::is_method(session), py::sibling(py::none()),  // is_method before the arguments
          py::arg("label") = py::none(), py::arg("regions") = py::none(), py::kw_only(), py::arg("note") = py::none(),
          py::arg("clear") = false, py::arg("vertices") = py::none(), py::arg("points") = py::none(),
          py::arg("screen") = py::none(), py::arg("view") = "iso", py::arg("size") = std::pair<int, int>(1280, 960),
          "Gives the regions (ids) or those under a stroke the label (a name or id), or none with clear=True "
          "(`scenemark label`, REF-13).");

  m.def(
      "edit",
      [](const std::filesystem::path& path, std::optional<std::string> author) {
        return std::make_shared<EditSession>(open_store(path, format::OpenMode::write), author.value_or(""));
      },
      py::arg("path"), py::kw_only(), py::arg("author") = py::none(),
      "Opens a document for editing (the writer's lock taken): use as `with scenemark.edit(path) as doc:`. "
      "author defaults as the CLI's --author does.");
}

}  // namespace sm::python
