#pragma once
// Tools ▸ Segment automatically…: the parameters of the segment command (paper §5) — mode, the
// graph's k and minimum supervertex size, the MRF's γ — each field starting at the chosen
// mode's default (spec/app.md APP-40). What it returns is the CLI's `segment` flags, so the app's
// change reads as `scenemark segment --mode … --k …` would record it.

#include <wx/choice.h>
#include <wx/dialog.h>
#include <wx/spinctrl.h>

#include "ops/command_requests.hpp"

namespace sm::app {

class SegmentDialog : public wxDialog {
 public:
  SegmentDialog(wxWindow* parent, bool replaces_regions);
  // The flags as the fields stand (only values that differ from the mode's default are set).
  ops::SegmentFlags flags() const;

 private:
  void mode_changed();  // fields back to the new mode's defaults

  wxChoice* mode_ = nullptr;
  wxSpinCtrlDouble* k_ = nullptr;
  wxSpinCtrl* min_size_ = nullptr;
  wxSpinCtrlDouble* gamma_ = nullptr;
};

}  // namespace sm::app
