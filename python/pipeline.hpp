#pragma once
// scenemark.import_mesh, import_scannet, segment, export_scannet, project, evaluate_oce: the CLI's
// verbs of the same names as functions, keyword arguments named like their flags.

#include <pybind11/pybind11.h>

namespace sm::python {

void register_pipeline(pybind11::module_& m);

}  // namespace sm::python
