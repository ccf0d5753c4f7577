#pragma once
// scenemark.Document: a stored document as Python reads it — the mesh and hierarchy as numpy
// arrays over the document's own memory, and its tables (regions, labels, frames, history,
// metadata) as plain values. scenemark.open gives a read-only one; an edit session is one too,
// whose state moves on with every command.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>

#include "format/document_store.hpp"
#include "ops/summary.hpp"

namespace sm::python {

// A change as Python sees it (Document.history's rows, what an edit command returns).
struct ChangeRow {
  ops::ChangeSummary summary;
};
ChangeRow change_row(const format::DocumentStore& store, const ops::Change& change);

class DocumentView {
 public:
  explicit DocumentView(std::shared_ptr<format::DocumentStore> store) : store_(std::move(store)) {}
  virtual ~DocumentView() = default;

  // The store; raises scenemark.UsageError once the document is closed, or while a command of
  // another thread works on it (its GIL released).
  format::DocumentStore& store() const;
  const model::Document& doc() const { return store().history().current(); }
  bool closed() const { return store_ == nullptr; }
  virtual void close();

  // Per-vertex dense indices (−1: none), computed once per history version.
  pybind11::array region_of_vertex() const;
  pybind11::array label_of_vertex() const;

 protected:
  std::shared_ptr<format::DocumentStore> store_;
  bool busy_ = false;  // a command runs without the GIL: nobody else may touch the store

 private:
  struct Cached {
    std::size_t version = 0;
    pybind11::array array;
  };
  mutable std::optional<Cached> region_cache_, label_cache_;
};

// Opens `path` read-only (the journal replayed, no lock taken), the GIL released meanwhile.
std::shared_ptr<format::DocumentStore> open_store(const std::filesystem::path& path, format::OpenMode mode);

void register_document(pybind11::module_& m);

}  // namespace sm::python
