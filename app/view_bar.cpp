#include "app/view_bar.hpp"

#include <wx/bitmap.h>
#include <wx/button.h>
#include <wx/dcmemory.h>
#include <wx/sizer.h>

#include "app/ui_text.hpp"

namespace sm::app {

namespace {
constexpr int kSwatch = 12;

wxBitmap swatch(const model::Rgb8& c, bool present) {
  wxBitmap bitmap(kSwatch, kSwatch);
  wxMemoryDC dc(bitmap);
  dc.SetBackground(present ? wxBrush(wxColour(c[0], c[1], c[2])) : *wxWHITE_BRUSH);
  dc.Clear();
  dc.SetPen(*wxBLACK_PEN);
  dc.SetBrush(*wxTRANSPARENT_BRUSH);
  dc.DrawRectangle(0, 0, kSwatch, kSwatch);
  return bitmap;
}

std::optional<ops::StrokeTool> tool_of(std::size_t button) {
  if (button == 0) return std::nullopt;
  return static_cast<ops::StrokeTool>(button - 1);
}
}  // namespace

ViewBar::ViewBar(wxWindow* parent, ViewBarEvents events) : wxPanel(parent), events_(std::move(events)) {
  auto* row = new wxBoxSizer(wxHORIZONTAL);
  const char* names[] = {"Navigate", "Merge (M)", "Extract (E)", "Split (S)"};
  const char* tips[] = {"Drag orbits, click picks; Shift / Alt / Ctrl + drag still merge / extract / split",
                        "Drag merges the regions under the stroke (or Shift+drag)",
                        "Drag extracts the supervertices under the stroke into a new region (or Alt+drag)",
                        "Drag splits the region under the stroke, its ends apart (or Ctrl+drag)"};
  for (std::size_t i = 0; i < tools_.size(); ++i) {
    tools_[i] = new wxToggleButton(this, wxID_ANY, names[i], wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
    tools_[i]->SetToolTip(tips[i]);
    tools_[i]->Bind(wxEVT_TOGGLEBUTTON, [this, i](wxCommandEvent&) {
      show_tool(tool_of(i));
      if (events_.tool) events_.tool(tool_of(i));
    });
    row->Add(tools_[i], 0, wxALIGN_CENTER_VERTICAL | wxRIGHT, 2);
  }
  row->AddSpacer(12);
  for (int s = 1; s <= LabelKeys::kSlots; ++s) {
    auto* b = new wxButton(this, wxID_ANY, wxString::Format("%d", s), wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
    b->Bind(wxEVT_BUTTON, [this, s](wxCommandEvent&) {
      if (events_.key) events_.key(s);
    });
    keys_[static_cast<std::size_t>(s - 1)] = b;
    row->Add(b, 0, wxALIGN_CENTER_VERTICAL | wxRIGHT, 2);
  }
  SetSizer(row);
  show_tool(std::nullopt);
}

void ViewBar::show_tool(std::optional<ops::StrokeTool> tool) {
  for (std::size_t i = 0; i < tools_.size(); ++i) tools_[i]->SetValue(tool_of(i) == tool);
}

void ViewBar::show_keys(const LabelKeys& keys, const model::Document* doc) {
  for (int s = 1; s <= LabelKeys::kSlots; ++s) {
    wxButton* b = keys_[static_cast<std::size_t>(s - 1)];
    const std::string& name = keys.pinned(s);
    const model::Label* label = doc && !name.empty() ? doc->label_by_name(name) : nullptr;
    b->SetLabel(wxString::FromUTF8(std::to_string(s) + " " + (name.empty() ? std::string("—") : name)));
    b->SetBitmap(swatch(label ? label->color : model::Rgb8{255, 255, 255}, label != nullptr));
    b->Enable(label != nullptr);
    b->SetToolTip(wxString::FromUTF8("Key " + std::to_string(s) +
                                     (name.empty() ? ": no label (select one in Labels, then Key…)"
                                                   : ": label " + name + (label ? "" : " (not in this document)"))));
  }
  Layout();
}

std::string ViewBar::key_text(int slot) const {
  if (slot < 1 || slot > LabelKeys::kSlots) return {};
  return keys_[static_cast<std::size_t>(slot - 1)]->GetLabel().utf8_string();
}

}  // namespace sm::app
