#include "python/arrays.hpp"

namespace py = pybind11;

namespace sm::python {

py::capsule owner_capsule(std::shared_ptr<const void> owner) {
  return py::capsule(new std::shared_ptr<const void>(std::move(owner)),
                     [](void* p) { delete static_cast<std::shared_ptr<const void>*>(p); });
}

void make_read_only(py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

}  // namespace sm::python
