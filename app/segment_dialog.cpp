#include "app/segment_dialog.hpp"

#include <wx/sizer.h>
#include <wx/stattext.h>

#include <cmath>

#include "app/ui_text.hpp"
#include "ops/segment.hpp"

namespace sm::app {

namespace {
constexpr const char* kModes[] = {"scan", "paper", "scannet"};
constexpr const char* kModeHelp[] = {"real scans: the paper's graph at their resolution, colour-contrast MRF",
                                     "the paper's literal parameters (k 500, min size 20, γ 0.5)",
                                     "ScanNet's Segmentator supervertices, the paper's MRF"};

ops::SegmentRequest defaults(int mode) { return ops::SegmentRequest::of(static_cast<ops::SegmentMode>(mode)); }
}  // namespace

SegmentDialog::SegmentDialog(wxWindow* parent, bool replaces_regions)
    : wxDialog(parent, wxID_ANY, ui("Segment automatically")) {
  auto* column = new wxBoxSizer(wxVERTICAL);
  auto* grid = new wxFlexGridSizer(2, 6, 8);
  mode_ = new wxChoice(this, wxID_ANY);
  for (int m = 0; m < 3; ++m) mode_->Append(ui(std::string(kModes[m]) + " — " + kModeHelp[m]));
  mode_->SetSelection(0);
  k_ = new wxSpinCtrlDouble(this, wxID_ANY, "", wxDefaultPosition, wxDefaultSize, wxSP_ARROW_KEYS, 1e-4, 1e6, 500, 0.01);
  k_->SetDigits(4);
  min_size_ = new wxSpinCtrl(this, wxID_ANY, "", wxDefaultPosition, wxDefaultSize, wxSP_ARROW_KEYS, 1, 1000000, 20);
  gamma_ = new wxSpinCtrlDouble(this, wxID_ANY, "", wxDefaultPosition, wxDefaultSize, wxSP_ARROW_KEYS, 0, 100, 0.5, 0.05);
  gamma_->SetDigits(3);
  const auto row = [&](const char* label, wxWindow* field) {
    grid->Add(new wxStaticText(this, wxID_ANY, ui(label)), 0, wxALIGN_CENTER_VERTICAL);
    grid->Add(field, 1, wxEXPAND);
  };
  row("Mode", mode_);
  row("k (graph threshold)", k_);
  row("Minimum supervertex size (vertices)", min_size_);
  row("γ (MRF Potts weight)", gamma_);
  grid->AddGrowableCol(1);
  column->Add(grid, 0, wxEXPAND | wxALL, 10);
  if (replaces_regions)
    column->Add(new wxStaticText(this, wxID_ANY,
                                 ui("This replaces the regions; their labels are carried onto the new ones by vertex "
                                    "majority. Undo brings the old ones back.")),
                0, wxLEFT | wxRIGHT, 10);
  column->Add(CreateStdDialogButtonSizer(wxOK | wxCANCEL), 0, wxEXPAND | wxALL, 10);
  SetSizerAndFit(column);
  mode_->Bind(wxEVT_CHOICE, [this](wxCommandEvent&) { mode_changed(); });
  mode_changed();
}

void SegmentDialog::mode_changed() {
  const ops::SegmentRequest d = defaults(mode_->GetSelection());
  k_->SetValue(d.graph.k);
  min_size_->SetValue(static_cast<int>(d.graph.min_size));
  gamma_->SetValue(d.mrf.gamma);
}

ops::SegmentFlags SegmentDialog::flags() const {
  const int mode = mode_->GetSelection();
  const ops::SegmentRequest d = defaults(mode);
  ops::SegmentFlags f;
  f.mode = kModes[mode];
  // Only what the annotator changed, so the change's title reads like the CLI line they'd type.
  if (std::abs(k_->GetValue() - d.graph.k) > 1e-9 * std::max(1.0, d.graph.k)) f.k = k_->GetValue();
  if (static_cast<std::uint32_t>(min_size_->GetValue()) != d.graph.min_size)
    f.min_size = static_cast<std::uint32_t>(min_size_->GetValue());
  if (std::abs(gamma_->GetValue() - d.mrf.gamma) > 1e-9) f.gamma = gamma_->GetValue();
  return f;
}

}  // namespace sm::app
