#pragma once
// scenemark.Error and its subclasses: an sm::Error raised into Python with the CLI's exit code,
// its kind and the message the CLI prints after "scenemark: error: ".

#include <pybind11/pybind11.h>

#include "model/error.hpp"

namespace sm::python {

void register_errors(pybind11::module_& m);
// scenemark.DataWarning, the category of the importers' warnings.
pybind11::handle data_warning();
// Raises `error` as the scenemark.Error subclass of its exit code.
[[noreturn]] void raise(const Error& error);
// A usage error of the Python API (exit code 2, as the CLI's argument errors).
[[noreturn]] void raise_usage(const std::string& message);

// The value of `result`, or raises its error.
template <typename T>
T value_or_raise(Result<T> result) {
  if (!result) raise(result.error());
  return std::move(*result);
}
inline void check(const Status& status) {
  if (!status) raise(status.error());
}

}  // namespace sm::python
