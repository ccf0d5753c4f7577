#include "app/bench_mode.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "app/main_frame.hpp"
#include "app/refine_tools.hpp"

namespace sm::app {

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

void run_bench(MainFrame& frame, const std::string& out_path, long long launch_ns, double open_seconds,
               double open_wait_seconds) {
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "scenemark-app: cannot write %s\n", out_path.c_str());
    frame.Close(true);
    return;
  }
  SceneView& view = frame.view();
  view.draw_now(true);  // the first frame of the document (coarse, as the app shows it first)
  const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now().time_since_epoch()).count();
  if (launch_ns > 0) std::fprintf(out, "start_open %.6f s\n", static_cast<double>(now_ns - launch_ns) * 1e-9);
  std::fprintf(out, "open %.6f s\n", open_seconds);
  std::fprintf(out, "open_wait %.6f s\n", open_wait_seconds);
  if (!frame.session().is_open()) {
    // No document: the start alone (window, GL context, first frame), the baseline of start_open.
    std::fclose(out);
    frame.Close(true);
    return;
  }
  std::fprintf(out, "vertices %zu count\n", frame.session().document().mesh().vertex_count());
  std::fprintf(out, "coarse_faces %zu count\n", view.coarse_faces());

  std::vector<double> moving, still;
  for (int i = 0; i < 12; ++i) {
    view.orbit_step(6, 2);
    moving.push_back(view.draw_now(true).seconds);
  }
  for (int i = 0; i < 3; ++i) still.push_back(view.draw_now(false).seconds);
  std::fprintf(out, "redraw_moving %.6f s\n", median(moving));
  std::fprintf(out, "redraw_moving_max %.6f s\n", *std::max_element(moving.begin(), moving.end()));
  std::fprintf(out, "redraw_still %.6f s\n", median(still));

  // APP-35: the stroke preview while dragging — a merge stroke across the middle of the view,
  // growing as mouse events would bring it; each step picks the vertices under the stroke so far,
  // resolves what it touches (ops::stroke_touch) and uploads the flags. (The redraw that follows
  // is the redraw_still figure.) The first point, as on the button press, draws the id buffer.
  view.fit();
  view.draw_now(false);
  {
    const wxSize size = view.GetClientSize();
    std::vector<wxPoint> points{wxPoint(size.x / 4, size.y / 2)};
    view.begin_stroke_for_bench(StrokeTool::merge, points);
    view.update_preview();
    std::vector<double> steps, frames;
    for (int x = size.x / 4 + 12; x < 3 * size.x / 4; x += 12) {
      points.emplace_back(x, size.y / 2 + (x / 12) % 3);
      view.begin_stroke_for_bench(StrokeTool::merge, points);
      const auto start = std::chrono::steady_clock::now();
      view.update_preview();
      steps.push_back(seconds_since(start));
      frames.push_back(steps.back() + view.draw_now(true).seconds);  // + the coarse redraw it asks for
    }
    std::fprintf(out, "stroke_preview_regions %zu count\n", view.preview().regions.size());
    std::fprintf(out, "stroke_preview_steps %zu count\n", steps.size());
    if (!steps.empty()) {
      std::fprintf(out, "stroke_preview_update %.6f s\n", median(steps));
      std::fprintf(out, "stroke_preview_update_max %.6f s\n", *std::max_element(steps.begin(), steps.end()));
      std::fprintf(out, "stroke_preview_frame %.6f s\n", median(frames));
    }
    view.cancel_stroke();
  }

  // A merge of the two regions either side of a boundary at the centre of the view, as the
  // self-test's Shift+drag does, timed without the mouse.
  if (auto ends = view.boundary_stroke()) {
    const auto a = view.region_at(ends->first), b = view.region_at(ends->second);
    const auto& doc = frame.session().document();
    std::vector<model::VertexIndex> stroke{doc.vertices_of(*a).front(), doc.vertices_of(*b).front()};
    // The command and the view's update are timed apart: the listener is off during the edit.
    frame.session().set_listener({});
    const auto start = std::chrono::steady_clock::now();
    auto done = apply_stroke(frame.session(), StrokeTool::merge, stroke);
    const double command = seconds_since(start);
    frame.session().set_listener([&frame] { frame.document_changed(); });
    if (done) {
      const auto update_start = std::chrono::steady_clock::now();
      view.document_changed();  // colours diffed, changed runs uploaded, flags
      const double update = seconds_since(update_start);
      const std::size_t recoloured = view.last_color_upload_vertices();
      const double draw = view.draw_now(true).seconds;
      frame.document_changed();  // panels and title, as after any change
      std::fprintf(out, "merge_command %.6f s\n", command);
      std::fprintf(out, "merge_view_update %.6f s\n", update);
      std::fprintf(out, "merge_view_draw %.6f s\n", draw);
      std::fprintf(out, "merge_view_total %.6f s\n", update + draw);
      std::fprintf(out, "merge_recoloured_vertices %zu count\n", recoloured);
    } else {
      std::fprintf(stderr, "scenemark-app: bench merge failed: %s\n", done.error().what().c_str());
    }
  }
  std::fclose(out);
  frame.Close(true);
}

}  // namespace sm::app
