#include "app/segment_task.hpp"

#include "app/change_meta.hpp"

namespace sm::app {

SegmentTask::SegmentTask(model::Document copy, ops::Uuid parent, ops::ChangeMeta meta, ops::SegmentRequest request,
                         Done done) {
  worker_ = std::thread([copy = std::move(copy), parent, meta = std::move(meta), request, done = std::move(done)]() mutable {
    ops::Change change = background_change(parent, meta);
    ops::ChangeBuilder builder(copy, change.id);  // entity ids derive from the id the change will carry
    auto report = ops::segment(builder, request);
    if (!report) {
      done(report.error());
      return;
    }
    change.ops = builder.finish();
    done(std::move(change));
  });
}

SegmentTask::~SegmentTask() {
  if (worker_.joinable()) worker_.join();
}

}  // namespace sm::app
