#include "app/scene_view.hpp"

#include <wx/dcclient.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace sm::app {

namespace {

wxGLAttributes canvas_attributes() {
  wxGLAttributes a;
  a.PlatformDefaults().RGBA().DoubleBuffer().Depth(24).EndList();
  return a;
}

// A movement of at most this many pixels between press and release is a click, not a drag.
constexpr int kClickSlop = 3;
// The camera counts as settled (full detail, fresh id buffer) this long after its last move.
constexpr int kSettleMs = 180;

}  // namespace

SceneView::SceneView(wxWindow* parent, const DocumentSession& session, SceneViewEvents events)
    : wxGLCanvas(parent, canvas_attributes(), wxID_ANY, wxDefaultPosition, wxDefaultSize, wxWANTS_CHARS),
      session_(session),
      events_(std::move(events)),
      settle_(this) {
  wxGLContextAttrs context;
  context.PlatformDefaults().CoreProfile().OGLVersion(3, 3).EndList();
  context_ = new wxGLContext(this, nullptr, &context);
  if (!context_->IsOK()) {
    gl_failed_ = true;
  }
  Bind(wxEVT_PAINT, &SceneView::on_paint, this);
  Bind(wxEVT_SIZE, &SceneView::on_size, this);
  Bind(wxEVT_MOUSEWHEEL, &SceneView::on_wheel, this);
  for (auto type : {wxEVT_LEFT_DOWN, wxEVT_LEFT_UP, wxEVT_MIDDLE_DOWN, wxEVT_MIDDLE_UP, wxEVT_RIGHT_DOWN, wxEVT_RIGHT_UP,
                    wxEVT_MOTION, wxEVT_LEAVE_WINDOW})
    Bind(type, &SceneView::on_mouse, this);
  Bind(wxEVT_TIMER, &SceneView::on_settle, this, settle_.GetId());
  // Esc while the button is held: the pointer grab of a drag can keep the key from the frame's
  // hook (APP-30), so the view cancels its own stroke too.
  Bind(wxEVT_KEY_DOWN, [this](wxKeyEvent& e) {
    if (e.GetKeyCode() == WXK_ESCAPE && cancel_stroke()) {
      if (events_.status) events_.status("Stroke cancelled: nothing recorded");
      return;
    }
    e.Skip();
  });
  // Painting the background ourselves avoids flicker (GTK would clear it first).
  SetBackgroundStyle(wxBG_STYLE_PAINT);
}

SceneView::~SceneView() {
  // GL objects are deleted while their context is current; without one they die with it.
  if (gl_ready_ && SetCurrent(*context_)) renderer_.reset();
  else (void)renderer_.release();  // no context to delete them in: they go with the context
  delete context_;
}

bool SceneView::make_current() {
  if (gl_failed_ || !IsShownOnScreen()) return false;
  if (!SetCurrent(*context_)) return false;
  if (!gl_ready_) {
    if (epoxy_gl_version() < 33) {
      gl_failed_ = true;
      if (events_.fatal)
        events_.fatal(Error(ErrorCode::unsupported, "the 3D view needs OpenGL 3.3 core; this driver offers " +
                                                        std::to_string(epoxy_gl_version() / 10) + "." +
                                                        std::to_string(epoxy_gl_version() % 10)));
      return false;
    }
    renderer_ = std::make_unique<SceneRenderer>();
    if (Status s = renderer_->init(); !s) {
      gl_failed_ = true;
      if (events_.fatal) events_.fatal(s.error());
      return false;
    }
    gl_ready_ = true;
    document_changed();
  }
  return true;
}

wxPoint SceneView::to_pixels(wxPoint p) const {
  const double s = GetContentScaleFactor();
  return {static_cast<int>(std::lround(p.x * s)), static_cast<int>(std::lround(p.y * s))};
}

Eigen::Vector2i SceneView::pixel_of(const wxMouseEvent& e) const {
  const wxPoint p = to_pixels(e.GetPosition());
  return {p.x, p.y};
}

DrawRequest SceneView::request(bool coarse) const {
  DrawRequest r;
  r.view_projection = camera_.view_projection();
  r.light_direction = -camera_.forward();
  r.width = camera_.width();
  r.height = camera_.height();
  r.wireframe = wireframe_;
  r.coarse = coarse;
  return r;
}

void SceneView::document_changed() {
  if (!gl_ready_) {
    if (!make_current()) return;  // make_current calls back here once GL is up
    return;
  }
  if (!make_current()) return;
  if (!session_.is_open()) {
    if (mesh_) {
      renderer_ = std::make_unique<SceneRenderer>();
      if (Status s = renderer_->init(); !s && events_.fatal) events_.fatal(s.error());
      mesh_ = nullptr;
      segmentation_ = nullptr;
      colors_.invalidate();
    }
    Refresh(false);
    return;
  }
  const model::Document& doc = session_.document();
  if (mesh_ != &doc.mesh()) {
    if (prepared_ && prepared_->mesh == &doc.mesh())
      renderer_->set_mesh(*prepared_);
    else
      renderer_->set_mesh(doc.mesh());
    prepared_.reset();
    mesh_ = &doc.mesh();
    segmentation_ = nullptr;
    colors_.invalidate();
    selected_.reset();
    hovered_.reset();
    fit();
    // The first frame of a new scene comes at the coarse level (fast), full detail once settled.
    navigated();
  }
  if (segmentation_ != doc.segmentation().get() || !renderer_->has_supervertices()) {
    renderer_->set_segmentation(doc.segmentation().get(), doc.mesh().vertex_count());
    segmentation_ = doc.segmentation().get();
  }
  if (selected_ && !doc.has_region(*selected_)) selected_.reset();
  if (hovered_ && !doc.has_region(*hovered_)) hovered_.reset();
  update_colors();
  update_flags();
  update_frame_lines();
  Refresh(false);
}

void SceneView::update_colors() {
  if (!session_.is_open()) return;
  const auto runs = colors_.update(session_.document(), color_by_);
  renderer_->upload_colors(colors_.colors(), runs);
  last_upload_vertices_ = 0;
  for (const auto& r : runs) last_upload_vertices_ += r.count;
}

void SceneView::update_flags() {
  if (!session_.is_open()) return;
  const model::Document& doc = session_.document();
  std::vector<std::uint8_t> flags(doc.supervertex_count(), 0);
  for (model::SupervertexIndex s = 0; s < flags.size(); ++s) {
    const model::RegionId r = doc.region_of(s);
    std::uint8_t f = 0;
    if (hide_labelled_ && doc.region(r)->annotation.label != model::LabelId::none) f |= flag::hidden;
    if ((selected_ && r == *selected_) || std::binary_search(highlighted_.begin(), highlighted_.end(), r))
      f |= flag::selected;
    if (std::binary_search(preview_.regions.begin(), preview_.regions.end(), r) ||
        std::binary_search(preview_.supervertices.begin(), preview_.supervertices.end(), s))
      f |= flag::preview;
    if (hovered_ && r == *hovered_) f |= flag::hovered;
    flags[s] = f;
  }
  // Only hiding changes what the id buffer sees; hover and selection do not.
  bool hidden_changed = flags.size() != flags_.size();
  for (std::size_t s = 0; !hidden_changed && s < flags.size(); ++s)
    hidden_changed = ((flags[s] ^ flags_[s]) & flag::hidden) != 0;
  if (hidden_changed) ids_valid_ = false;
  flags_ = std::move(flags);
  renderer_->upload_flags(flags_);
}

void SceneView::update_frame_lines() {
  std::vector<Eigen::Vector3f> lines;
  if (session_.is_open() && frame_ && *frame_ < session_.document().frames().size()) {
    const model::Frame& f = session_.document().frames()[*frame_];
    const auto box = [&] {
      Eigen::AlignedBox3f b;
      for (const auto& p : session_.document().mesh().positions()) b.extend(p);
      return b;
    }();
    // The frustum's depth is a fraction of the scene, so it reads at any scale.
    const double depth = 0.12 * box.diagonal().norm();
    const auto& k = f.intrinsics;
    const auto world = [&](double u, double v) {
      const Eigen::Vector4d c((u - k.cx) / k.fx * depth, (v - k.cy) / k.fy * depth, depth, 1.0);
      return Eigen::Vector3f((f.camera_to_world * c).head<3>().cast<float>());
    };
    const Eigen::Vector3f eye = f.camera_to_world.topRightCorner<3, 1>().cast<float>();
    const double w = k.width - 0.5, h = k.height - 0.5;
    const Eigen::Vector3f corners[4] = {world(-0.5, -0.5), world(w, -0.5), world(w, h), world(-0.5, h)};
    for (int i = 0; i < 4; ++i) {
      lines.insert(lines.end(), {eye, corners[i], corners[i], corners[(i + 1) % 4]});
    }
    // A tick on the top edge shows which way is up in the image.
    const Eigen::Vector3f top = 0.5f * (corners[0] + corners[1]);
    lines.insert(lines.end(), {top, top + 0.15f * (corners[0] - corners[3])});
  }
  renderer_->set_lines(lines);
}

void SceneView::set_color_by(ops::ColorBy by) {
  color_by_ = by;
  if (!make_current()) return;
  update_colors();
  Refresh(false);
}

void SceneView::set_wireframe(bool on) {
  wireframe_ = on;
  Refresh(false);
}

void SceneView::set_hide_labelled(bool on) {
  hide_labelled_ = on;
  if (!make_current()) return;
  update_flags();
  Refresh(false);
}

void SceneView::set_frame(std::optional<std::size_t> frame) {
  frame_ = frame;
  if (!make_current()) return;
  update_frame_lines();
  Refresh(false);
}

void SceneView::set_selected(std::optional<model::RegionId> region) {
  selected_ = region;
  if (!make_current()) return;
  update_flags();
  Refresh(false);
}

void SceneView::fit() {
  if (!session_.is_open()) return;
  Eigen::AlignedBox3f box;
  for (const auto& p : session_.document().mesh().positions()) box.extend(p);
  camera_.fit(box);
  ids_valid_ = false;
  Refresh(false);
}

void SceneView::set_preset(OrbitCamera::Preset preset) {
  camera_.set_preset(preset);
  fit();
}

void SceneView::show_region(model::RegionId region) {
  if (!session_.is_open() || !session_.document().has_region(region)) return;
  Eigen::AlignedBox3f box;
  const auto& positions = session_.document().mesh().positions();
  for (const auto v : session_.document().vertices_of(region)) box.extend(positions[v]);
  camera_.frame(box);
  ids_valid_ = false;
  set_selected(region);
}

void SceneView::set_highlighted(std::vector<model::RegionId> regions) {
  std::sort(regions.begin(), regions.end());
  highlighted_ = std::move(regions);
  if (!make_current()) return;
  update_flags();
  Refresh(false);
}

void SceneView::show_regions(const std::vector<model::RegionId>& regions) {
  if (!session_.is_open()) return;
  Eigen::AlignedBox3f box;
  const auto& positions = session_.document().mesh().positions();
  for (const auto r : regions)
    if (session_.document().has_region(r))
      for (const auto v : session_.document().vertices_of(r)) box.extend(positions[v]);
  if (box.isEmpty()) return;
  // The box grown by its size on every side (at least half a metre): the object with its
  // neighbours around it, so the annotator sees where it is.
  const Eigen::Vector3f margin = box.sizes().cwiseMax(Eigen::Vector3f::Constant(0.5f));
  camera_.frame(Eigen::AlignedBox3f(box.min() - margin, box.max() + margin));
  ids_valid_ = false;
  navigated();
}

void SceneView::on_paint(wxPaintEvent&) {
  wxPaintDC dc(this);  // required by wx even when OpenGL draws everything
  if (!make_current()) return;
  // While a stroke is drawn the preview changes at every mouse event: the coarse level keeps up
  // with the hand (full detail again once the stroke is released or cancelled).
  renderer_->draw(request(navigating_ || drag_ == Drag::stroke));
  SwapBuffers();
}

void SceneView::on_size(wxSizeEvent& event) {
  const wxPoint px = to_pixels({GetClientSize().x, GetClientSize().y});
  camera_.set_viewport(px.x, px.y);
  ids_valid_ = false;
  Refresh(false);
  event.Skip();
}

SceneView::Timing SceneView::draw_now(bool coarse) {
  Timing t;
  if (!make_current()) return t;  // (the renderer exists only once GL is up)
  t.coarse = coarse && renderer_->coarse_faces() > 0;
  const auto start = std::chrono::steady_clock::now();
  renderer_->draw(request(coarse));
  glFinish();
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  SwapBuffers();
  return t;
}

std::vector<std::uint8_t> SceneView::screenshot(int& width, int& height) {
  width = camera_.width();
  height = camera_.height();
  if (!make_current()) return {};
  renderer_->draw(request(false));
  glFinish();
  auto pixels = renderer_->read_rgb(width, height);
  SwapBuffers();
  return pixels;
}

void SceneView::orbit_step(float dx, float dy) {
  camera_.orbit(dx, dy);
  ids_valid_ = false;
}

const IdBuffer& SceneView::ids() {
  if (!ids_valid_ && make_current()) {
    DrawRequest r = request(false);
    ids_.ids = renderer_->draw_ids(r);
    ids_.width = r.width;
    ids_.height = r.height;
    ids_.view_projection = r.view_projection;
    ids_valid_ = true;
  }
  return ids_;
}

std::optional<model::RegionId> SceneView::region_at(wxPoint window_point) {
  if (!session_.is_open() || !session_.document().is_segmented()) return std::nullopt;
  const wxPoint p = to_pixels(window_point);
  const auto v = vertex_at(ids(), session_.document().mesh(), p.x, p.y);
  if (!v) return std::nullopt;
  return session_.document().region_of_vertex(*v);
}

std::optional<std::pair<wxPoint, wxPoint>> SceneView::boundary_stroke() {
  const wxSize size = GetClientSize();
  constexpr int kRun = 10;  // pixels of one region on each side of the boundary
  for (int dy = 0; dy < size.y / 3; dy += 7) {
    for (int sign : {1, -1}) {
      const int y = size.y / 2 + sign * dy;
      for (int x = size.x / 3; x < 2 * size.x / 3; ++x) {
        auto left = region_at({x, y}), right = region_at({x + 1, y});
        if (!left || !right || *left == *right) continue;
        bool clean = true;
        for (int k = 1; k <= kRun && clean; ++k)
          clean = region_at({x - k, y}) == left && region_at({x + 1 + k, y}) == right;
        if (clean) return std::pair{wxPoint(x - kRun + 2, y), wxPoint(x + kRun - 1, y)};
      }
    }
  }
  return std::nullopt;
}

std::optional<model::SupervertexIndex> SceneView::supervertex_at(wxPoint window_point) {
  if (!session_.is_open() || !session_.document().is_segmented()) return std::nullopt;
  const wxPoint p = to_pixels(window_point);
  const auto v = vertex_at(ids(), session_.document().mesh(), p.x, p.y);
  if (!v) return std::nullopt;
  return session_.document().segmentation()->supervertex_of(*v);
}

std::optional<std::pair<wxPoint, wxPoint>> SceneView::region_stroke() {
  const wxSize size = GetClientSize();
  constexpr int kMargin = 3, kShortest = 16;  // pixels kept off the region's edge; shortest stroke
  for (int dy = 0; dy < size.y / 3; dy += 7) {
    for (int sign : {1, -1}) {
      const int y = size.y / 2 + sign * dy;
      // Runs of one region along the row; try each long enough one.
      for (int x = size.x / 4; x < 3 * size.x / 4;) {
        const auto region = region_at({x, y});
        int end = x + 1;
        while (end < 3 * size.x / 4 && region_at({end, y}) == region) ++end;
        const int from = x + kMargin, to = end - 1 - kMargin;
        x = end;
        if (!region || to - from < kShortest) continue;
        const auto first = supervertex_at({from, y}), last = supervertex_at({to, y});
        if (!first || !last || *first == *last) continue;
        std::set<model::SupervertexIndex> touched;
        for (int k = from; k <= to; ++k)
          if (auto s = supervertex_at({k, y})) touched.insert(*s);
        if (touched.size() < session_.document().region(*region)->supervertices.size())
          return std::pair{wxPoint(from, y), wxPoint(to, y)};
      }
    }
  }
  return std::nullopt;
}

void SceneView::navigated() {
  navigating_ = true;
  ids_valid_ = false;
  settle_.StartOnce(kSettleMs);
  Refresh(false);
}

void SceneView::on_settle(wxTimerEvent&) {
  navigating_ = false;
  Refresh(false);
}

void SceneView::on_wheel(wxMouseEvent& event) {
  if (drag_ == Drag::stroke) return;  // the stroke's pixels hold for the camera it began with
  const int delta = event.GetWheelDelta() > 0 ? event.GetWheelDelta() : 120;
  const wxPoint at = to_pixels(event.GetPosition());
  camera_.zoom_at(static_cast<float>(event.GetWheelRotation()) / static_cast<float>(delta), static_cast<float>(at.x),
                  static_cast<float>(at.y));
  navigated();
}

void SceneView::update_preview() {
  ops::StrokeTouch touch;
  preview_vertices_.clear();
  if (drag_ == Drag::stroke && session_.is_open() && session_.document().is_segmented()) {
    preview_vertices_ = stroke_vertices(ids(), session_.document().mesh(), stroke_);
    if (!preview_vertices_.empty())
      if (auto t = ops::stroke_touch(session_.document(), tool_, ops::VertexStroke{preview_vertices_})) touch = std::move(*t);
  }
  std::sort(touch.regions.begin(), touch.regions.end());
  std::sort(touch.supervertices.begin(), touch.supervertices.end());
  if (touch.regions == preview_.regions && touch.supervertices == preview_.supervertices) return;
  preview_ = std::move(touch);
  if (make_current()) update_flags();
  Refresh(false);
}

bool SceneView::cancel_stroke() {
  if (drag_ != Drag::stroke) return false;
  if (HasCapture()) ReleaseMouse();
  drag_ = Drag::none;
  stroke_.clear();
  update_preview();  // clears it
  return true;
}

void SceneView::begin_stroke_for_bench(StrokeTool tool, const std::vector<wxPoint>& points) {
  drag_ = Drag::stroke;
  tool_ = tool;
  stroke_.clear();
  for (const auto& p : points) {
    const wxPoint px = to_pixels(p);
    stroke_.emplace_back(px.x, px.y);
  }
}

void SceneView::on_mouse(wxMouseEvent& event) {
  const wxPoint p = event.GetPosition();
  if (event.ButtonDown()) {
    SetFocus();
    if (!HasCapture()) CaptureMouse();
    drag_start_ = drag_last_ = p;
    drag_moved_ = false;
    stroke_.clear();
    const bool modifier = event.ShiftDown() || event.AltDown() || event.ControlDown();
    if (event.LeftDown() && (modifier || sticky_tool_)) {
      drag_ = Drag::stroke;
      tool_ = event.ShiftDown()     ? StrokeTool::merge
              : event.AltDown()     ? StrokeTool::extract
              : event.ControlDown() ? StrokeTool::split
                                    : *sticky_tool_;
      (void)ids();  // the camera is still during a stroke: one id pass serves all of it
      stroke_.push_back(pixel_of(event));
      update_preview();
    } else if (sticky_tool_ && event.RightDown()) {
      drag_ = Drag::orbit;  // with a tool on, the right button orbits (the left one draws)
    } else {
      drag_ = event.LeftDown() ? Drag::orbit : Drag::pan;
    }
    return;
  }
  if (event.Dragging() && drag_ != Drag::none) {
    const wxPoint d = p - drag_last_;
    drag_last_ = p;
    if (std::abs(p.x - drag_start_.x) > kClickSlop || std::abs(p.y - drag_start_.y) > kClickSlop) drag_moved_ = true;
    if (drag_ == Drag::stroke) {
      stroke_.push_back(pixel_of(event));
      update_preview();
    } else if (drag_moved_) {
      if (drag_ == Drag::orbit) camera_.orbit(static_cast<float>(d.x), static_cast<float>(d.y));
      else camera_.pan(static_cast<float>(d.x) * static_cast<float>(GetContentScaleFactor()),
                       static_cast<float>(d.y) * static_cast<float>(GetContentScaleFactor()));
      navigated();
    }
    return;
  }
  if (event.ButtonUp() && drag_ != Drag::none) {
    if (HasCapture()) ReleaseMouse();
    const Drag was = drag_;
    drag_ = Drag::none;
    if (was == Drag::stroke) {
      stroke_.push_back(pixel_of(event));
      drag_ = Drag::stroke;
      update_preview();  // APP-35: exactly the vertices the preview showed are committed
      drag_ = Drag::none;
      std::vector<model::VertexIndex> vertices = std::move(preview_vertices_);
      stroke_.clear();
      update_preview();  // clears it
      if (sticky_tool_ && !drag_moved_ && events_.pick) {
        events_.pick(region_at(p));  // a click with a tool on still picks
      } else if (session_.is_open() && events_.stroke) {
        events_.stroke(tool_, std::move(vertices));
      }
    } else if (was == Drag::orbit && !drag_moved_ && events_.pick) {
      events_.pick(region_at(p));
    }
    return;
  }
  if (event.Moving() && !navigating_ && session_.is_open() && session_.document().is_segmented()) {
    const auto under = region_at(p);
    if (under != hovered_) {
      hovered_ = under;
      update_flags();
      Refresh(false);
    }
  }
  if (event.Leaving() && hovered_) {
    hovered_.reset();
    if (make_current()) update_flags();
    Refresh(false);
  }
}

}  // namespace sm::app
