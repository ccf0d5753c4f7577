// The native part of the scenemark package (python/scenemark/__init__.py re-exports it).
#include <pybind11/pybind11.h>

#include "python/document_view.hpp"
#include "python/edit_session.hpp"
#include "python/errors.hpp"
#include "python/pipeline.hpp"

PYBIND11_MODULE(_scenemark, m) {
  m.doc() = "scenemark's documents as numpy arrays, and its commands through the same ops and journal as the CLI";
  m.attr("__version__") = "0.1.0";
  sm::python::register_errors(m);
  sm::python::register_document(m);
  sm::python::register_edit_session(m);
  sm::python::register_pipeline(m);
}
