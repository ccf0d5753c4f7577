#pragma once
// The Warnings tab (spec/app.md APP-42): what the last import warned about, one line each
// ("scan_vh_clean_2.0.010000.segs.json: segIndices: …"), readable and copyable in the app instead
// of only counted in the status bar.

#include <wx/listbox.h>

#include <string>
#include <vector>

namespace sm::app {

class WarningsPanel : public wxListBox {
 public:
  explicit WarningsPanel(wxWindow* parent) : wxListBox(parent, wxID_ANY) {}
  void show(const std::vector<std::string>& warnings) {
    Clear();
    for (const auto& w : warnings) Append(wxString::FromUTF8(w));
  }
};

}  // namespace sm::app
