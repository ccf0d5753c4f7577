#include "app/document_preload.hpp"

namespace sm::app {

DocumentPreload::DocumentPreload(std::filesystem::path path) : path_(std::move(path)) {
  result_ = std::async(std::launch::async, [p = path_] {
    PreloadedDocument out{p, format::DocumentStore::open(p, format::OpenMode::write), {}};
    if (out.store) out.upload = prepare_mesh_upload(out.store->history().current().mesh());
    return out;
  });
}

DocumentPreload::~DocumentPreload() {
  if (result_.valid()) result_.wait();
}

PreloadedDocument DocumentPreload::take() { return result_.get(); }

}  // namespace sm::app
