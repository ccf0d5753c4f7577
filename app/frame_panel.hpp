#pragma once
// The 2D panel (issue 9 item 7, issue 11 item 5; spec/app.md APP-13 … APP-14): the colour image
// of the current frame (paths relative to the document's folder) with previous / next, and the
// frame's mask over it (ops::mask_overlay, as `scenemark mask overlay` draws it). "Project"
// computes the masks of every frame in the background with a progress bar (ops::project_masks,
// the code of `scenemark project`; Projected or Aligned picks plain projection or projection
// plus contour alignment) and records them as one change. With Brush on, a drag on the image
// paints the region selected in the 3D view (or erases) — one ops::edit_mask change per stroke,
// undoable like every change. The 3D view draws the current frame's camera.

#include <wx/bitmap.h>
#include <wx/button.h>
#include <wx/checkbox.h>
#include <wx/gauge.h>
#include <wx/panel.h>
#include <wx/radiobox.h>
#include <wx/choice.h>
#include <wx/stattext.h>
#include <wx/timer.h>
#include <wx/tglbtn.h>

#include <functional>
#include <memory>
#include <optional>

#include <filesystem>

#include "app/background_job.hpp"
#include "app/document_session.hpp"
#include "ops/change.hpp"
#include "ops/mask_edit.hpp"     // algo::PixelPoint, the brush path
#include "ops/mask_overlay.hpp"  // algo::RgbImage

namespace sm::app {

struct FramePanelHooks {
  std::function<void(std::optional<std::size_t>)> frame_changed;  // the new current frame
  std::function<std::optional<model::RegionId>()> selected;       // the 3D view's selection: what the brush paints
  std::function<void(const std::string&)> status;
  std::function<void(const std::string&, const Error&)> failed;
  std::function<bool()> document_busy;  // another job is about to change the document
};

class FramePanel : public wxPanel {
 public:
  FramePanel(wxWindow* parent, DocumentSession& session, FramePanelHooks hooks);
  ~FramePanel() override;
  void document_changed();
  void step(int delta);
  std::optional<std::size_t> current() const { return current_; }

  // Projects every frame in the background (aligned when the Aligned choice is set).
  void start_projection();
  void cancel_projection();
  bool projecting() const { return job_ != nullptr; }
  void set_aligned(bool aligned);
  void set_brush(bool on);
  bool brush() const;
  // Where image pixel `p` of the current frame is on the canvas (window coordinates), if shown.
  std::optional<wxPoint> canvas_point(algo::PixelPoint p) const;
  wxWindow& canvas() { return *canvas_; }
  // Paints (or erases) a brush stroke through image pixels, as a drag on the canvas does.
  void paint(const std::vector<algo::PixelPoint>& path);
  // Points the frames at their image folder again, as `scenemark frames relink` does (FR2D-51):
  // one change; a folder that lacks a frame's image is an error dialog and records nothing.
  void relink_images(const std::filesystem::path& images);

 private:
  struct Outcome;
  void load();
  void make_overlay();
  void refresh_controls();
  void on_paint(wxPaintEvent&);
  void on_mouse(wxMouseEvent& event);
  void on_tick(wxTimerEvent&);
  void projection_done(std::shared_ptr<Outcome> outcome);
  // The image's place on the canvas: scale and offset (none when no image is shown).
  struct Placement {
    double scale = 1;
    int x = 0, y = 0, width = 0, height = 0;
  };
  std::optional<Placement> placement() const;

  DocumentSession& session_;
  FramePanelHooks hooks_;
  wxStaticText* caption_ = nullptr;
  wxWindow* canvas_ = nullptr;
  wxButton *project_ = nullptr, *cancel_ = nullptr, *relink_ = nullptr;
  wxRadioBox* method_ = nullptr;
  wxCheckBox *show_mask_ = nullptr, *erase_ = nullptr;
  wxToggleButton* brush_ = nullptr;
  wxChoice* radius_ = nullptr;  // brush radius in image pixels
  int radius() const;
  wxGauge* gauge_ = nullptr;
  algo::RgbImage rgb_;   // the frame's colour image (width 0: none)
  wxImage shown_;        // the colour image, or the overlay when the frame has a mask
  std::string problem_;
  std::optional<std::size_t> current_;
  std::unique_ptr<BackgroundJob> job_;
  bool job_cancelled_ = false;
  wxTimer tick_;
  std::vector<algo::PixelPoint> stroke_;  // the brush path being drawn, image pixels
};

}  // namespace sm::app
