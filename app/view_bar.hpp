#pragma once
// The strip above the 3D view (spec/app.md APP-30, APP-34): the stroke tools as toggle buttons
// (Navigate, Merge M, Extract E, Split S — a drag with a tool on needs no modifier, and Alt+drag,
// which most window managers take, is not the only way to extract), and the label bar: keys 1 … 9
// with the labels pinned to them, each a button that assigns its label to the selection.

#include <wx/button.h>
#include <wx/panel.h>
#include <wx/tglbtn.h>

#include <array>
#include <functional>
#include <optional>

#include "app/label_keys.hpp"
#include "ops/stroke_command.hpp"

namespace sm::app {

struct ViewBarEvents {
  std::function<void(std::optional<ops::StrokeTool>)> tool;  // none: navigate
  std::function<void(int)> key;                              // a label key's button, 1 … 9
};

class ViewBar : public wxPanel {
 public:
  ViewBar(wxWindow* parent, ViewBarEvents events);

  // Shows the tool in use (the buttons follow keys and modifiers too).
  void show_tool(std::optional<ops::StrokeTool> tool);
  // Shows the keys' labels with their colours; a pinned name the document lacks is greyed.
  void show_keys(const LabelKeys& keys, const model::Document* doc);
  // The text on key `slot`'s button (tests, screenshots).
  std::string key_text(int slot) const;

 private:
  ViewBarEvents events_;
  std::array<wxToggleButton*, 4> tools_{};  // navigate, merge, extract, split
  std::array<wxButton*, LabelKeys::kSlots> keys_{};
};

}  // namespace sm::app
