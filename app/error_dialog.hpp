#pragma once
// Every error the annotator must see goes through here: a modal dialog that says what failed
// and why (with the file or entity the error names), and a line on stderr for logs and tests.

#include <wx/window.h>

#include <functional>
#include <string>

#include "model/error.hpp"

namespace sm::app {

// `what` is the action that failed: "Cannot open room.smk".
void show_error(wxWindow* parent, const std::string& what, const Error& error);

// Told of every error dialog as it opens (the self-test answers it with real key presses).
void set_error_observer(std::function<void(const std::string& text)> observer);
// Whether an error dialog is open, and whether it is on screen with the keyboard focus (a key
// pressed before that would go to the window behind it).
bool error_dialog_open();
// Ends the open error dialog's modal loop (as Cancel would); its show_error call then returns.
void dismiss_error_dialog();
bool error_dialog_has_focus();

}  // namespace sm::app
