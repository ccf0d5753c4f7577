#include "app/frame_panel.hpp"

#include <wx/button.h>
#include <wx/dcbuffer.h>
#include <wx/image.h>
#include <wx/sizer.h>

#include <algorithm>
#include <cstring>

#include "app/ui_text.hpp"
#include "format/image_io.hpp"

namespace sm::app {

FramePanel::FramePanel(wxWindow* parent, const DocumentSession& session,
                       std::function<void(std::optional<std::size_t>)> changed)
    : wxPanel(parent), session_(session), changed_(std::move(changed)) {
  auto* sizer = new wxBoxSizer(wxVERTICAL);
  auto* row = new wxBoxSizer(wxHORIZONTAL);
  auto* previous = new wxButton(this, wxID_ANY, ui("◀"), wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  auto* next = new wxButton(this, wxID_ANY, ui("▶"), wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  caption_ = new wxStaticText(this, wxID_ANY, "no frames");
  row->Add(previous, 0, wxRIGHT, 2);
  row->Add(next, 0, wxRIGHT, 6);
  row->Add(caption_, 1, wxALIGN_CENTER_VERTICAL);
  sizer->Add(row, 0, wxEXPAND | wxALL, 4);
  canvas_ = new wxWindow(this, wxID_ANY, wxDefaultPosition, wxSize(240, 180));
  canvas_->SetBackgroundStyle(wxBG_STYLE_PAINT);
  sizer->Add(canvas_, 1, wxEXPAND | wxALL, 4);
  SetSizer(sizer);
  previous->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { step(-1); });
  next->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { step(1); });
  canvas_->Bind(wxEVT_PAINT, &FramePanel::on_paint, this);
  canvas_->Bind(wxEVT_SIZE, [this](wxSizeEvent& e) {
    canvas_->Refresh();
    e.Skip();
  });
}

void FramePanel::document_changed() {
  const std::size_t n = session_.is_open() ? session_.document().frames().size() : 0;
  std::optional<std::size_t> wanted = n == 0 ? std::nullopt : std::optional(std::min(current_.value_or(0), n - 1));
  if (wanted != current_ || (n > 0 && !image_.IsOk() && problem_.empty())) {
    current_ = wanted;
    load();
    if (changed_) changed_(current_);
  }
}

void FramePanel::step(int delta) {
  if (!current_) return;
  const auto n = static_cast<long>(session_.document().frames().size());
  const long next = std::clamp(static_cast<long>(*current_) + delta, 0L, n - 1);
  if (static_cast<std::size_t>(next) == *current_) return;
  current_ = static_cast<std::size_t>(next);
  load();
  if (changed_) changed_(current_);
}

void FramePanel::load() {
  image_ = wxBitmap();
  problem_.clear();
  if (!current_) {
    caption_->SetLabel("no frames");
    canvas_->Refresh();
    return;
  }
  const model::Frame& f = session_.document().frames()[*current_];
  caption_->SetLabel(wxString::Format("frame %zu / %zu", *current_ + 1, session_.document().frames().size()));
  if (f.color_image.empty()) {
    problem_ = "this frame has no colour image";
  } else {
    auto rgb = format::read_image(session_.folder() / f.color_image);
    if (!rgb) {
      problem_ = rgb.error().what();
    } else {
      wxImage image(rgb->width, rgb->height, false);
      std::memcpy(image.GetData(), rgb->pixels.data(), rgb->pixels.size());
      image_ = wxBitmap(image);
    }
  }
  canvas_->Refresh();
}

void FramePanel::on_paint(wxPaintEvent&) {
  wxAutoBufferedPaintDC dc(canvas_);
  dc.SetBackground(wxBrush(wxColour(40, 42, 46)));
  dc.Clear();
  const wxSize size = canvas_->GetClientSize();
  if (image_.IsOk()) {
    // Fit the image into the panel, keeping its aspect.
    const double s = std::min(static_cast<double>(size.x) / image_.GetWidth(), static_cast<double>(size.y) / image_.GetHeight());
    const int w = std::max(1, static_cast<int>(image_.GetWidth() * s)), h = std::max(1, static_cast<int>(image_.GetHeight() * s));
    const wxBitmap scaled(image_.ConvertToImage().Scale(w, h, wxIMAGE_QUALITY_BILINEAR));
    dc.DrawBitmap(scaled, (size.x - w) / 2, (size.y - h) / 2);
  } else if (!problem_.empty()) {
    dc.SetTextForeground(wxColour(230, 120, 100));
    dc.DrawText(wxString::FromUTF8(problem_), 6, 6);
  }
}

}  // namespace sm::app
