#pragma once
// scenemark.edit(path): an editing session on a stored document, the CLI's editing verbs as
// methods. Each method is one command of the CLI: the same ops/refine_commands and
// format/command_run code, one change each, journaled before it returns; leaving the session
// ends it as a CLI command ends (format::finish_command) and lets go of the writer's lock.

#include <pybind11/pybind11.h>

#include "python/document_view.hpp"

namespace sm::python {

void register_edit_session(pybind11::module_& m);

}  // namespace sm::python
