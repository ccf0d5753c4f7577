#include "app/frame_panel.hpp"

#include <wx/dcbuffer.h>
#include <wx/dirdlg.h>
#include <wx/image.h>
#include <wx/sizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "app/change_meta.hpp"
#include "app/ui_text.hpp"
#include "format/frame_images.hpp"
#include "format/image_io.hpp"
#include "ops/mask_edit.hpp"
#include "ops/mask_overlay.hpp"
#include "ops/project_masks.hpp"

namespace sm::app {

namespace {
constexpr int kTickMs = 100;

wxImage to_wx(const algo::RgbImage& rgb) {
  wxImage image(rgb.width, rgb.height, false);
  std::memcpy(image.GetData(), rgb.pixels.data(), rgb.pixels.size());
  return image;
}
}  // namespace

// What the projection job hands back to the UI thread.
struct FramePanel::Outcome {
  std::optional<Error> error;
  ops::Change change;
  ops::ProjectReport report;
};

FramePanel::FramePanel(wxWindow* parent, DocumentSession& session, FramePanelHooks hooks)
    : wxPanel(parent), session_(session), hooks_(std::move(hooks)), tick_(this) {
  auto* sizer = new wxBoxSizer(wxVERTICAL);
  auto* row = new wxBoxSizer(wxHORIZONTAL);
  auto* previous = new wxButton(this, wxID_ANY, ui("◀"), wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  auto* next = new wxButton(this, wxID_ANY, ui("▶"), wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  caption_ = new wxStaticText(this, wxID_ANY, "no frames");
  row->Add(previous, 0, wxRIGHT, 2);
  row->Add(next, 0, wxRIGHT, 6);
  row->Add(caption_, 1, wxALIGN_CENTER_VERTICAL);
  sizer->Add(row, 0, wxEXPAND | wxALL, 4);

  auto* projection = new wxBoxSizer(wxHORIZONTAL);
  const wxString methods[] = {"Projected", "Aligned"};
  method_ = new wxRadioBox(this, wxID_ANY, "", wxDefaultPosition, wxDefaultSize, 2, methods, 2, wxRA_SPECIFY_COLS);
  method_->SetToolTip("Projected: the regions rendered into each frame. Aligned: their contours then moved onto the "
                      "colour image's edges (paper §8)");
  project_ = new wxButton(this, wxID_ANY, "Project", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  project_->SetToolTip("Compute every frame's mask in the background (one change)");
  projection->Add(method_, 0, wxALIGN_CENTER_VERTICAL | wxRIGHT, 4);
  projection->Add(project_, 0, wxALIGN_CENTER_VERTICAL | wxRIGHT, 4);
  relink_ = new wxButton(this, wxID_ANY, "Images…", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  relink_->SetToolTip("The frames' images are elsewhere (a copied document): choose the folder they are in (one change)");
  projection->Add(relink_, 0, wxALIGN_CENTER_VERTICAL);
  sizer->Add(projection, 0, wxLEFT | wxRIGHT, 4);

  auto* progress = new wxBoxSizer(wxHORIZONTAL);
  gauge_ = new wxGauge(this, wxID_ANY, 1000, wxDefaultPosition, wxSize(-1, 14));
  cancel_ = new wxButton(this, wxID_ANY, "Cancel", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  progress->Add(gauge_, 1, wxALIGN_CENTER_VERTICAL | wxRIGHT, 3);
  progress->Add(cancel_, 0);
  sizer->Add(progress, 0, wxEXPAND | wxLEFT | wxRIGHT, 4);

  auto* painting = new wxBoxSizer(wxHORIZONTAL);
  show_mask_ = new wxCheckBox(this, wxID_ANY, "Mask");
  show_mask_->SetValue(true);
  brush_ = new wxToggleButton(this, wxID_ANY, "Brush", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  brush_->SetToolTip("Drag on the image to paint the region selected in the 3D view (or erase); one change a stroke");
  // A few radii in a choice: GTK's spin button needs more width than the side panel has.
  const wxString radii[] = {"r 2", "r 5", "r 10", "r 20", "r 40"};
  radius_ = new wxChoice(this, wxID_ANY, wxDefaultPosition, wxDefaultSize, 5, radii);
  radius_->SetSelection(1);
  radius_->SetToolTip("Brush radius, image pixels");
  erase_ = new wxCheckBox(this, wxID_ANY, "Erase");
  painting->Add(show_mask_, 0, wxALIGN_CENTER_VERTICAL | wxRIGHT, 4);
  painting->Add(brush_, 0, wxALIGN_CENTER_VERTICAL | wxRIGHT, 2);
  painting->Add(radius_, 0, wxALIGN_CENTER_VERTICAL | wxRIGHT, 2);
  painting->Add(erase_, 0, wxALIGN_CENTER_VERTICAL);
  sizer->Add(painting, 0, wxALL, 4);

  canvas_ = new wxWindow(this, wxID_ANY, wxDefaultPosition, wxSize(240, 180));
  canvas_->SetBackgroundStyle(wxBG_STYLE_PAINT);
  sizer->Add(canvas_, 1, wxEXPAND | wxALL, 4);
  SetSizer(sizer);
  previous->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { step(-1); });
  next->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { step(1); });
  project_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { start_projection(); });
  relink_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) {
    wxDirDialog dialog(this, "The folder the frames' images are in",
                       wxString::FromUTF8(format::frame_image_folder(session_.folder(), session_.document()).string()),
                       wxDD_DEFAULT_STYLE | wxDD_DIR_MUST_EXIST);
    if (dialog.ShowModal() == wxID_OK) relink_images(std::filesystem::path(dialog.GetPath().utf8_string()));
  });
  cancel_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { cancel_projection(); });
  show_mask_->Bind(wxEVT_CHECKBOX, [this](wxCommandEvent&) {
    make_overlay();
    canvas_->Refresh();
  });
  brush_->Bind(wxEVT_TOGGLEBUTTON, [this](wxCommandEvent&) { refresh_controls(); });
  canvas_->Bind(wxEVT_PAINT, &FramePanel::on_paint, this);
  canvas_->Bind(wxEVT_SIZE, [this](wxSizeEvent& e) {
    canvas_->Refresh();
    e.Skip();
  });
  for (auto type : {wxEVT_LEFT_DOWN, wxEVT_LEFT_UP, wxEVT_MOTION})
    canvas_->Bind(type, &FramePanel::on_mouse, this);
  canvas_->Bind(wxEVT_MOUSE_CAPTURE_LOST, [this](wxMouseCaptureLostEvent&) { stroke_.clear(); });
  Bind(wxEVT_TIMER, &FramePanel::on_tick, this, tick_.GetId());
  refresh_controls();
}

FramePanel::~FramePanel() {
  tick_.Stop();
  job_.reset();  // waits for the worker before the panel goes
}

void FramePanel::document_changed() {
  const std::size_t n = session_.is_open() ? session_.document().frames().size() : 0;
  std::optional<std::size_t> wanted = n == 0 ? std::nullopt : std::optional(std::min(current_.value_or(0), n - 1));
  if (wanted != current_ || (n > 0 && rgb_.width == 0 && problem_.empty())) {
    current_ = wanted;
    load();
    if (hooks_.frame_changed) hooks_.frame_changed(current_);
  } else {
    // The same frame: its mask (or the regions' colours) may have changed.
    make_overlay();
    canvas_->Refresh();
  }
  refresh_controls();
}

void FramePanel::step(int delta) {
  if (!current_) return;
  const auto n = static_cast<long>(session_.document().frames().size());
  const long next = std::clamp(static_cast<long>(*current_) + delta, 0L, n - 1);
  if (static_cast<std::size_t>(next) == *current_) return;
  current_ = static_cast<std::size_t>(next);
  load();
  if (hooks_.frame_changed) hooks_.frame_changed(current_);
}

void FramePanel::load() {
  rgb_ = algo::RgbImage();
  problem_.clear();
  if (!current_) {
    caption_->SetLabel("no frames");
    make_overlay();
    canvas_->Refresh();
    return;
  }
  const model::Frame& f = session_.document().frames()[*current_];
  if (f.color_image.empty()) {
    problem_ = "this frame has no colour image";
  } else {
    auto file = format::frame_image_file(format::frame_image_folder(session_.folder(), session_.document()), f.color_image);
    auto rgb = file ? format::read_image(*file) : Result<algo::RgbImage>(file.error());
    if (!rgb) problem_ = rgb.error().what();
    else rgb_ = std::move(*rgb);
  }
  make_overlay();
  canvas_->Refresh();
}

void FramePanel::make_overlay() {
  shown_ = wxImage();
  if (!current_ || !session_.is_open() || *current_ >= session_.document().frames().size()) return;
  const model::Document& doc = session_.document();
  const model::Frame& f = doc.frames()[*current_];
  const bool has_mask = doc.mask(f.id) != nullptr;
  // APP-36: frames numbered from 0, as the CLI and the change titles ("Paint mask of frame 0") number them.
  caption_->SetLabel(wxString::FromUTF8("frame " + std::to_string(*current_) + " (of 0 … " + std::to_string(doc.frames().size() - 1) +
                                        ")" + (has_mask ? ", masked" : "")));
  if (has_mask && show_mask_->GetValue()) {
    // The CLI's `mask overlay` picture: regions tinted by their colours, boundaries in white.
    auto overlay = ops::mask_overlay(doc, {*current_, ops::ColorBy::region, 0.5}, rgb_);
    if (overlay) {
      shown_ = to_wx(*overlay);
      return;
    }
    problem_ = overlay.error().what();
  }
  if (rgb_.width > 0) shown_ = to_wx(rgb_);
}

std::optional<FramePanel::Placement> FramePanel::placement() const {
  if (!shown_.IsOk()) return std::nullopt;
  const wxSize size = canvas_->GetClientSize();
  // Fit the image into the panel, keeping its aspect.
  Placement p;
  p.scale = std::min(static_cast<double>(size.x) / shown_.GetWidth(), static_cast<double>(size.y) / shown_.GetHeight());
  p.width = std::max(1, static_cast<int>(shown_.GetWidth() * p.scale));
  p.height = std::max(1, static_cast<int>(shown_.GetHeight() * p.scale));
  p.x = (size.x - p.width) / 2;
  p.y = (size.y - p.height) / 2;
  return p;
}

std::optional<wxPoint> FramePanel::canvas_point(algo::PixelPoint px) const {
  const auto p = placement();
  if (!p) return std::nullopt;
  return wxPoint(p->x + static_cast<int>((px.x + 0.5) * p->scale), p->y + static_cast<int>((px.y + 0.5) * p->scale));
}

void FramePanel::on_paint(wxPaintEvent&) {
  wxAutoBufferedPaintDC dc(canvas_);
  dc.SetBackground(wxBrush(wxColour(40, 42, 46)));
  dc.Clear();
  if (const auto p = placement()) {
    dc.DrawBitmap(wxBitmap(shown_.Scale(p->width, p->height, wxIMAGE_QUALITY_BILINEAR)), p->x, p->y);
    if (stroke_.size() > 0) {
      // The stroke being drawn, at the brush's width.
      const int width = std::max(1, static_cast<int>(std::lround(2 * radius() * p->scale)));
      dc.SetPen(wxPen(erase_->GetValue() ? wxColour(20, 20, 20) : wxColour(255, 230, 60), width));
      for (std::size_t i = 0; i < stroke_.size(); ++i) {
        const wxPoint a = *canvas_point(stroke_[i]), b = *canvas_point(stroke_[i + 1 < stroke_.size() ? i + 1 : i]);
        dc.DrawLine(a, b);
      }
    }
  }
  if (!problem_.empty()) {
    dc.SetTextForeground(wxColour(230, 120, 100));
    dc.DrawText(wxString::FromUTF8(problem_), 6, 6);
  }
}

int FramePanel::radius() const {
  static constexpr int kRadii[] = {2, 5, 10, 20, 40};
  const int at = radius_->GetSelection();
  return at < 0 ? 5 : kRadii[at];
}

bool FramePanel::brush() const { return brush_->GetValue(); }

void FramePanel::set_brush(bool on) {
  brush_->SetValue(on);
  refresh_controls();
}

void FramePanel::relink_images(const std::filesystem::path& images) {
  if (!session_.is_open()) return;
  const std::string title = "Relink frame images to " + images.string();  // the CLI's title
  Status s = session_.edit(title, [&](ops::ChangeBuilder& b) -> Status {
    auto root = format::relinked_image_root(session_.folder(), images, b.document());
    if (!root) return root.error();
    return b.set_metadata(format::kImageRootKey, *root);
  });
  if (!s) return hooks_.failed("Cannot relink the frames' images", s.error());
  load();
  canvas_->Refresh();
  if (hooks_.status) hooks_.status(title);
}

void FramePanel::set_aligned(bool aligned) { method_->SetSelection(aligned ? 1 : 0); }

void FramePanel::refresh_controls() {
  const bool frames = session_.is_open() && !session_.document().frames().empty();
  project_->Enable(frames && !projecting());
  relink_->Enable(frames && !projecting());
  method_->Enable(!projecting());
  cancel_->Enable(projecting());
  brush_->Enable(frames);
  canvas_->SetCursor(brush() ? wxCursor(wxCURSOR_PENCIL) : wxNullCursor);
}

void FramePanel::on_mouse(wxMouseEvent& event) {
  const auto p = placement();
  if (!brush() || !p || !current_) return event.Skip();
  const auto pixel = [&] {
    return algo::PixelPoint{static_cast<int>(std::floor((event.GetX() - p->x) / p->scale)),
                            static_cast<int>(std::floor((event.GetY() - p->y) / p->scale))};
  };
  if (event.LeftDown()) {
    stroke_ = {pixel()};
    if (!canvas_->HasCapture()) canvas_->CaptureMouse();
  } else if (event.Dragging() && !stroke_.empty()) {
    const auto q = pixel();
    if (q == stroke_.back()) return;
    stroke_.push_back(q);
  } else if (event.LeftUp() && !stroke_.empty()) {
    if (canvas_->HasCapture()) canvas_->ReleaseMouse();
    const auto path = std::move(stroke_);
    stroke_.clear();
    paint(path);
  } else {
    return;  // a move without the button: nothing to draw
  }
  canvas_->Refresh();
}

void FramePanel::paint(const std::vector<algo::PixelPoint>& path) {
  if (!current_ || !session_.is_open() || path.empty()) return;
  if (hooks_.document_busy && hooks_.document_busy()) {
    if (hooks_.status) hooks_.status("Brush: wait until the background job is done");
    wxBell();
    return;
  }
  ops::MaskEdit edit;
  edit.frame = *current_;
  edit.shape = ops::MaskEdit::Shape::brush;
  edit.points = path;
  edit.radius = radius();
  if (!erase_->GetValue()) {
    const auto region = hooks_.selected ? hooks_.selected() : std::nullopt;
    if (!region) {
      if (hooks_.status) hooks_.status("Brush: pick the region to paint in the 3D view first (or tick Erase)");
      wxBell();
      return;
    }
    edit.region = *region;
  }
  if (auto problem = edit.validate(); !problem.empty())
    return hooks_.failed("Cannot paint", Error(ErrorCode::invalid_argument, problem));
  // The command of `scenemark mask paint --brush`, with the CLI's title.
  const bool erase = edit.region == model::RegionId::none;
  const std::string title = std::string(erase ? "Erase" : "Paint") + " mask of frame " + std::to_string(edit.frame);
  std::size_t changed = 0;
  Status s = session_.edit(title, [&](ops::ChangeBuilder& b) -> Status {
    auto n = ops::edit_mask(b, edit);
    if (!n) return n.error();
    changed = *n;
    return {};
  });
  if (!s) return hooks_.failed(title + " failed", s.error());
  if (hooks_.status) hooks_.status(title + ": " + std::to_string(changed) + " pixels " + (erase ? "erased" : "painted"));
}

void FramePanel::start_projection() {
  if (!session_.is_open() || projecting() || session_.document().frames().empty()) return;
  if (hooks_.document_busy && hooks_.document_busy()) return;
  ops::ProjectRequest request;
  request.align = method_->GetSelection() == 1;
  if (auto problem = request.validate(); !problem.empty())
    return hooks_.failed("Cannot project", Error(ErrorCode::invalid_argument, problem));
  // The CLI's title (`scenemark project [--align]`).
  const std::string title = std::string(request.align ? "Project and align" : "Project") + " regions into frames";
  job_cancelled_ = false;
  // The worker projects into a copy of the document (sharing the mesh); the change it builds
  // follows the head as it is now, which edits cannot move meanwhile (MainFrame::busy).
  job_ = std::make_unique<BackgroundJob>([this, doc = session_.document(), parent = session_.history().head(),
                                          meta = change_meta(title), request, folder = session_.folder()](
                                             BackgroundJob::Control& control) mutable {
    auto outcome = std::make_shared<Outcome>();
    ops::Change change = background_change(parent, meta);
    ops::ChangeBuilder builder(doc, change.id);  // entity ids derive from the id the change will carry
    auto report = ops::project_masks(builder, request, format::frame_image_source(folder, builder.document()),
                                     [&control](std::size_t done, std::size_t total) { control.progress(done, total); },
                                     &control.cancel);
    if (report && !report->cancelled) {
      outcome->report = *report;
      change.ops = builder.finish();
      outcome->change = std::move(change);
    } else if (!report) {
      outcome->error = report.error();
    }
    CallAfter([this, outcome] { projection_done(outcome); });
  });
  gauge_->SetValue(0);
  tick_.Start(kTickMs);
  refresh_controls();
  if (hooks_.status) hooks_.status(title + " in the background …");
}

void FramePanel::cancel_projection() {
  if (!job_) return;
  // ops::project_masks stops after the frames under way; nothing of it is kept.
  job_cancelled_ = true;
  job_->cancel();
  if (hooks_.status) hooks_.status("Projection cancelled");
}

void FramePanel::on_tick(wxTimerEvent&) {
  if (job_) gauge_->SetValue(static_cast<int>(1000 * job_->fraction()));
}

void FramePanel::projection_done(std::shared_ptr<Outcome> outcome) {
  tick_.Stop();
  job_.reset();
  gauge_->SetValue(0);
  refresh_controls();
  if (job_cancelled_) return;
  if (outcome->error) return hooks_.failed("Projection failed", *outcome->error);
  const std::string title = outcome->change.title;
  if (Status s = session_.commit(std::move(outcome->change)); !s) return hooks_.failed("Cannot record the projection", s.error());
  if (hooks_.status)
    hooks_.status(title + ": " + std::to_string(outcome->report.frames) + " frame masks" +
                  (outcome->report.contours > 0 ? ", " + std::to_string(outcome->report.contours) + " contours aligned" : ""));
}

}  // namespace sm::app
