#pragma once
// --bench FILE: timings of the live app on the document it opened, written as
// "metric value unit" lines for tests/bench/app_bench to report. Measures:
//   start_open     launch (the driver's clock) → first frame of the opened document drawn
//                  (without a document: → first frame of the empty view, the baseline)
//   open           what opening costs the UI thread once the window is up: waiting for the
//                  worker that opened the file (open_wait), then the GPU upload and the panels
//   redraw_moving  one navigation step drawn (coarse level while the camera moves)
//   redraw_still   one frame at full detail (after the camera settles)
//   merge_command  the merge command (ops + journal)
//   merge_view     colours diffed and re-uploaded, then the frame redrawn (coarse)

#include <string>

namespace sm::app {

class MainFrame;

// Runs once the window is up; closes it when done.
// `open_wait_seconds`: the part of `open_seconds` the UI thread waited for the preloading worker.
void run_bench(MainFrame& frame, const std::string& out_path, long long launch_ns, double open_seconds,
               double open_wait_seconds);

}  // namespace sm::app
