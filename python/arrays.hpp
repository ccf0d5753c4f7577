#pragma once
// numpy arrays over memory that C++ owns: read-only views whose base keeps the owner alive, so an
// array stays valid as long as it exists, however the document it came from changes or goes.

#include <pybind11/numpy.h>

#include <memory>
#include <vector>

namespace sm::python {

// A read-only view of `rows` × `columns` elements of T at `data` (columns 0: one dimension),
// owned by `owner`.
template <typename T>
pybind11::array view(std::shared_ptr<const void> owner, const T* data, std::size_t rows, std::size_t columns = 0);

// An array that takes `values` over (no copy), read-only like the views.
template <typename T>
pybind11::array adopt(std::vector<T> values, std::size_t rows, std::size_t columns = 0);

// ---- implementation ----

pybind11::capsule owner_capsule(std::shared_ptr<const void> owner);
void make_read_only(pybind11::array& array);

template <typename T>
pybind11::array view(std::shared_ptr<const void> owner, const T* data, std::size_t rows, std::size_t columns) {
  std::vector<pybind11::ssize_t> shape{static_cast<pybind11::ssize_t>(rows)};
  if (columns) shape.push_back(static_cast<pybind11::ssize_t>(columns));
  pybind11::array out(pybind11::dtype::of<T>(), shape, std::vector<pybind11::ssize_t>{}, data, owner_capsule(std::move(owner)));
  make_read_only(out);
  return out;
}

template <typename T>
pybind11::array adopt(std::vector<T> values, std::size_t rows, std::size_t columns) {
  auto held = std::make_shared<const std::vector<T>>(std::move(values));
  return view<T>(held, held->data(), rows, columns);
}

}  // namespace sm::python
