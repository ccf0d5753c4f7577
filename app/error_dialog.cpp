#include "app/error_dialog.hpp"

#include <wx/button.h>
#include <wx/dialog.h>
#include <wx/sizer.h>
#include <wx/stattext.h>

#include <cstdio>

namespace sm::app {

namespace {
std::function<void(const std::string&)>& observer() {
  static std::function<void(const std::string&)> o;
  return o;
}
wxDialog* open_dialog = nullptr;  // the one being shown (modal: at most one at a time)
}  // namespace

bool error_dialog_open() { return open_dialog != nullptr; }

void dismiss_error_dialog() {
  if (open_dialog && open_dialog->IsModal()) open_dialog->EndModal(wxID_CANCEL);
}

bool error_dialog_has_focus() {
  if (!open_dialog || !open_dialog->IsShownOnScreen()) return false;
  for (wxWindow* w = wxWindow::FindFocus(); w; w = w->GetParent())
    if (w == open_dialog) return true;
  return false;
}

void set_error_observer(std::function<void(const std::string&)> o) { observer() = std::move(o); }

void show_error(wxWindow* parent, const std::string& what, const Error& error) {
  const std::string text = what + "\n\n" + error.what() + "\n(" + to_string(error.code) + ")";
  std::fprintf(stderr, "scenemark-app: %s: %s\n", what.c_str(), error.what().c_str());
  // Our own dialog rather than the native message box: it behaves the same under every
  // window manager and under Xvfb (none), and Enter dismisses it.
  wxDialog dialog(parent, wxID_ANY, "scenemark", wxDefaultPosition, wxDefaultSize, wxDEFAULT_DIALOG_STYLE);
  auto* sizer = new wxBoxSizer(wxVERTICAL);
  auto* message = new wxStaticText(&dialog, wxID_ANY, wxString::FromUTF8(text));
  message->Wrap(520);
  sizer->Add(message, 1, wxALL | wxEXPAND, 16);
  auto* ok = new wxButton(&dialog, wxID_OK, "OK");
  ok->SetDefault();
  sizer->Add(ok, 0, wxALL | wxALIGN_RIGHT, 12);
  dialog.SetSizerAndFit(sizer);
  dialog.CentreOnParent();
  ok->SetFocus();
  if (observer()) observer()(text);
  open_dialog = &dialog;
  dialog.ShowModal();
  open_dialog = nullptr;
}

}  // namespace sm::app
