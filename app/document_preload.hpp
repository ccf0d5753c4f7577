#pragma once
// Opening a big document costs about as much as starting the window and OpenGL (decoding the
// file, the normals and the coarse level of a 1.5M-vertex scene: most of a second each under
// llvmpipe on 2 cores). scenemark-app DOC.smk does both at once: a worker opens the document
// and prepares its mesh upload while the UI thread starts, so start + open costs the longer of
// the two instead of their sum. No wxWidgets or OpenGL on the worker.

#include <filesystem>
#include <future>

#include "app/scene_renderer.hpp"
#include "format/document_store.hpp"

namespace sm::app {

struct PreloadedDocument {
  std::filesystem::path path;
  Result<format::DocumentStore> store;
  MeshUpload upload;  // for store->history().current().mesh(), when the store opened
};

class DocumentPreload {
 public:
  // Starts opening `path` (for writing, as DocumentSession::open does) on a worker thread.
  explicit DocumentPreload(std::filesystem::path path);
  ~DocumentPreload();  // waits for the worker
  DocumentPreload(const DocumentPreload&) = delete;
  DocumentPreload& operator=(const DocumentPreload&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Waits for the worker and hands over what it made (once).
  PreloadedDocument take();

 private:
  std::filesystem::path path_;
  std::future<PreloadedDocument> result_;
};

}  // namespace sm::app
