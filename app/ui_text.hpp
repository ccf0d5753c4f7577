#pragma once
// Our sources are UTF-8 ("…", "▶"), but wxString reads a plain char* in the C library's locale,
// which under a test runner is often "C": such text would come out empty. Spell it ui("…").

#include <wx/string.h>

#include <string>

namespace sm::app {

inline wxString ui(const char* utf8) { return wxString::FromUTF8(utf8); }
inline wxString ui(const std::string& utf8) { return wxString::FromUTF8(utf8); }

}  // namespace sm::app
