#pragma once
// The 2D panel: the colour image of the current frame (paths relative to the document's
// folder), with previous / next. The 3D view draws the same frame's camera.

#include <wx/bitmap.h>
#include <wx/panel.h>
#include <wx/stattext.h>

#include <functional>
#include <optional>

#include "app/document_session.hpp"

namespace sm::app {

class FramePanel : public wxPanel {
 public:
  // `changed` hears the new current frame (none when the document has no frames).
  FramePanel(wxWindow* parent, const DocumentSession& session, std::function<void(std::optional<std::size_t>)> changed);
  void document_changed();
  void step(int delta);
  std::optional<std::size_t> current() const { return current_; }

 private:
  void load();
  void on_paint(wxPaintEvent&);

  const DocumentSession& session_;
  std::function<void(std::optional<std::size_t>)> changed_;
  wxStaticText* caption_ = nullptr;
  wxWindow* canvas_ = nullptr;
  wxBitmap image_;
  std::string problem_;
  std::optional<std::size_t> current_;
};

}  // namespace sm::app
