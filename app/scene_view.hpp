#pragma once
// The 3D view: a wxGLCanvas (OpenGL 3.3 core) that shows the document and turns the
// annotator's gestures into requests — orbit / pan / zoom change only the camera (app state,
// never history); a click picks a region; Shift / Alt / Ctrl + drag, or a drag with a tool on
// (M / E / S, the bar above the view), is a merge / extract / split stroke, its preview drawn
// live (APP-35) and handed to the frame as the vertices under it on release (one command per
// stroke); Esc cancels it.

// libepoxy must come before any GL header, and wx/glcanvas.h pulls in GL/gl.h.
#include <epoxy/gl.h>

#include <wx/glcanvas.h>
#include <wx/timer.h>

#include <functional>
#include <memory>
#include <optional>

#include "app/document_session.hpp"
#include "app/orbit_camera.hpp"
#include "app/scene_renderer.hpp"
#include "app/stroke_picker.hpp"
#include "ops/stroke_command.hpp"

namespace sm::app {

using ops::StrokeTool;

struct SceneViewEvents {
  std::function<void(StrokeTool, std::vector<model::VertexIndex>)> stroke;
  std::function<void(std::optional<model::RegionId>)> pick;
  std::function<void(const std::string&)> status;
  std::function<void(const Error&)> fatal;  // OpenGL unusable
};

class SceneView : public wxGLCanvas {
 public:
  SceneView(wxWindow* parent, const DocumentSession& session, SceneViewEvents events);
  ~SceneView() override;

  // Picks up whatever changed in the document: mesh, segmentation, colours, visibility.
  void document_changed();
  // The CPU half of the next mesh upload, computed elsewhere ahead of time (used when the
  // document's mesh is `upload.mesh`).
  void set_prepared_mesh(MeshUpload upload) { prepared_ = std::move(upload); }

  void set_color_by(ops::ColorBy by);
  ops::ColorBy color_by() const { return color_by_; }
  void set_wireframe(bool on);
  void set_hide_labelled(bool on);
  void set_frame(std::optional<std::size_t> frame);  // whose camera to draw
  void set_selected(std::optional<model::RegionId> region);
  std::optional<model::RegionId> selected() const { return selected_; }
  void fit();
  void set_preset(OrbitCamera::Preset preset);
  void show_region(model::RegionId region);  // frames it and selects it
  // Regions tinted like the selection besides it (a search proposal, a guided merge's result);
  // empty: none. Ids that no longer exist are ignored.
  void set_highlighted(std::vector<model::RegionId> regions);
  const std::vector<model::RegionId>& highlighted() const { return highlighted_; }
  // Frames these regions with their surroundings: their box grown by its size on every side.
  void show_regions(const std::vector<model::RegionId>& regions);

  // Drawing on demand (tests, screenshots, benchmarks): draws now and waits for the GPU.
  struct Timing {
    double seconds = 0;
    bool coarse = false;
  };
  Timing draw_now(bool coarse);
  std::vector<std::uint8_t> screenshot(int& width, int& height);
  // The camera moves as a drag would (benchmark: one navigation step).
  void orbit_step(float dx, float dy);
  bool gl_ready() const { return gl_ready_; }
  std::size_t coarse_faces() const { return renderer_ ? renderer_->coarse_faces() : 0; }
  // Screen (window) positions of the vertices of two neighbouring regions, near the centre of
  // the view: where a test's stroke across one boundary starts and ends.
  std::optional<std::pair<wxPoint, wxPoint>> boundary_stroke();
  // A stroke inside one region, its ends on different supervertices, touching some but not all
  // of the region's supervertices: where a test's extract or split stroke goes.
  std::optional<std::pair<wxPoint, wxPoint>> region_stroke();
  // The region under a window position (through the id buffer).
  std::optional<model::RegionId> region_at(wxPoint window_point);
  std::optional<model::SupervertexIndex> supervertex_at(wxPoint window_point);
  std::size_t last_color_upload_vertices() const { return last_upload_vertices_; }

  // The tool a plain left drag uses (APP-34); none: a left drag orbits.
  void set_tool(std::optional<StrokeTool> tool) { sticky_tool_ = tool; }
  std::optional<StrokeTool> tool() const { return sticky_tool_; }
  bool stroking() const { return drag_ == Drag::stroke; }
  // Drops the stroke being drawn, recording nothing (Esc); false when none was.
  bool cancel_stroke();
  // APP-35: what the stroke being drawn will touch (ops::stroke_touch of the vertices under it so
  // far), and the vertices themselves: on release exactly these are committed.
  const ops::StrokeTouch& preview() const { return preview_; }
  const std::vector<model::VertexIndex>& preview_vertices() const { return preview_vertices_; }
  // Recomputes the preview from the stroke's pixels and redraws its flags (the benchmark's step).
  void update_preview();
  // Benchmarks: a stroke with `tool` through these window points, left unreleased.
  void begin_stroke_for_bench(StrokeTool tool, const std::vector<wxPoint>& points);

 private:
  bool make_current();
  void on_paint(wxPaintEvent&);
  void on_size(wxSizeEvent&);
  void on_mouse(wxMouseEvent& event);
  void on_wheel(wxMouseEvent& event);
  void on_settle(wxTimerEvent&);

  void navigated();  // the camera moved: coarse drawing until it settles
  void update_colors();
  void update_flags();
  void update_frame_lines();
  const IdBuffer& ids();
  wxPoint to_pixels(wxPoint window) const;
  Eigen::Vector2i pixel_of(const wxMouseEvent& e) const;
  DrawRequest request(bool coarse) const;

  const DocumentSession& session_;
  SceneViewEvents events_;
  wxGLContext* context_ = nullptr;
  bool gl_ready_ = false, gl_failed_ = false;
  std::unique_ptr<SceneRenderer> renderer_;  // exists once OpenGL is up
  OrbitCamera camera_;
  VertexColorCache colors_;
  std::vector<std::uint8_t> flags_;
  IdBuffer ids_;
  bool ids_valid_ = false;

  std::optional<MeshUpload> prepared_;
  const model::Mesh* mesh_ = nullptr;                  // what the GPU buffers hold
  const model::Segmentation* segmentation_ = nullptr;  // (identity only, never dereferenced stale)
  ops::ColorBy color_by_ = ops::ColorBy::region;
  bool wireframe_ = false, hide_labelled_ = false;
  std::optional<std::size_t> frame_;
  std::optional<model::RegionId> selected_, hovered_;
  std::vector<model::RegionId> highlighted_;  // sorted
  std::size_t last_upload_vertices_ = 0;

  // Gesture state.
  enum class Drag { none, orbit, pan, stroke } drag_ = Drag::none;
  StrokeTool tool_ = StrokeTool::merge;            // of the stroke being drawn
  std::optional<StrokeTool> sticky_tool_;          // chosen by key or bar
  ops::StrokeTouch preview_;                       // sorted, for update_flags
  std::vector<model::VertexIndex> preview_vertices_;
  wxPoint drag_start_, drag_last_;
  bool drag_moved_ = false;
  std::vector<Eigen::Vector2i> stroke_;
  bool navigating_ = false;
  wxTimer settle_;
};

}  // namespace sm::app
