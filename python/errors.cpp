#include "python/errors.hpp"

#include "ops/exit_codes.hpp"

namespace py = pybind11;

namespace sm::python {

namespace {

// One Python class per exit code of spec/cli.md; each carries `exit_code`.
struct ErrorClasses {
  py::object base, usage, io, invalid_input, conflict, data_warning;
};
ErrorClasses& classes() {
  static auto* c = new ErrorClasses;  // set once at import, never destroyed: outlives the interpreter's teardown
  return *c;
}

py::object make_class(py::module_& m, const char* name, py::handle base, ops::ExitCode code, const char* doc) {
  py::object cls = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc((std::string("scenemark.") + name).c_str(), doc, base.ptr(), nullptr));
  if (!cls) throw py::error_already_set();
  cls.attr("exit_code") = static_cast<int>(code);
  m.attr(name) = cls;
  return cls;
}

[[noreturn]] void raise_as(const py::object& cls, const std::string& what, const char* kind, const std::string& message,
                           const std::string& context) {
  py::object error = cls(what);
  error.attr("kind") = kind;
  error.attr("message") = message;
  error.attr("context") = context;
  PyErr_SetObject(cls.ptr(), error.ptr());
  throw py::error_already_set();
}

}  // namespace

void register_errors(py::module_& m) {
  auto& c = classes();
  c.base = make_class(m, "Error", PyExc_Exception, ops::ExitCode::internal_error,
                      "An error of scenemark: str(e) is the message the CLI prints after 'scenemark: error: '; "
                      "e.exit_code is the CLI's exit code, e.kind the error's kind (\"not found\", \"i/o error\", …), "
                      "e.message and e.context its two parts.");
  c.usage = make_class(m, "UsageError", c.base, ops::ExitCode::usage,
                       "An argument the function cannot take (the CLI exits 2 for these).");
  c.io = make_class(m, "IoError", c.base, ops::ExitCode::io_error, "The operating system refused (exit code 3).");
  c.invalid_input = make_class(m, "InvalidInputError", c.base, ops::ExitCode::invalid_input,
                               "Bad input: a damaged file, an unknown id, a precondition the document does not meet "
                               "(exit code 4).");
  c.conflict = make_class(m, "ConflictError", c.base, ops::ExitCode::conflict,
                          "Another writer holds the document, or changes do not follow its head (exit code 5).");
  c.data_warning = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "scenemark.DataWarning", "A warning about the data an importer or exporter read (the CLI's 'scenemark: warning: ').",
      PyExc_UserWarning, nullptr));
  if (!c.data_warning) throw py::error_already_set();
  m.attr("DataWarning") = c.data_warning;
}

py::handle data_warning() { return classes().data_warning; }

void raise(const Error& error) {
  auto& c = classes();
  const py::object* cls = &c.base;
  switch (ops::exit_code_for(error.code)) {
    case ops::ExitCode::io_error: cls = &c.io; break;
    case ops::ExitCode::invalid_input: cls = &c.invalid_input; break;
    case ops::ExitCode::conflict: cls = &c.conflict; break;
    default: break;
  }
  raise_as(*cls, error.what(), to_string(error.code), error.message, error.context);
}

void raise_usage(const std::string& message) { raise_as(classes().usage, message, "usage", message, ""); }

}  // namespace sm::python
