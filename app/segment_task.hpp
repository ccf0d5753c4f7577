#pragma once
// Segmentation (ops::segment, seconds on a big scan) off the UI thread: it runs on a copy of
// the document (copies share the mesh) and yields the recorded change, which the UI thread
// then commits through the store — so the journal and the history only ever see the UI thread.

#include <atomic>
#include <functional>
#include <memory>
#include <thread>

#include "ops/change.hpp"
#include "ops/segment.hpp"

namespace sm::app {

class SegmentTask {
 public:
  // Called on the worker thread when done; the receiver must hop to the UI thread itself.
  using Done = std::function<void(Result<ops::Change>)>;

  // `parent` is the head the change will follow; `meta` says who and when.
  SegmentTask(model::Document copy, ops::Uuid parent, ops::ChangeMeta meta, ops::SegmentRequest request, Done done);
  ~SegmentTask();  // waits for the worker (it cannot be interrupted mid-algorithm)
  SegmentTask(const SegmentTask&) = delete;
  SegmentTask& operator=(const SegmentTask&) = delete;

 private:
  std::thread worker_;
};

}  // namespace sm::app
