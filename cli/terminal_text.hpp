#pragma once
// Text from a document or an input file (label names, titles, authors, notes, paths) as the
// terminal is shown it: control characters and bytes that are not UTF-8 are printed as escapes
// (\e, \x9b, \t …), so a name cannot move the cursor, recolour or retitle the terminal, or hide
// what follows it (spec/cli.md, CLI-82). The document keeps the text as it is; JSON output
// escapes it by JSON's own rules.

#include <string>
#include <string_view>

namespace sm::cli {

std::string terminal_text(std::string_view text);
// The same, keeping line breaks: for messages that are several lines by design.
std::string terminal_lines(std::string_view text);

}  // namespace sm::cli
