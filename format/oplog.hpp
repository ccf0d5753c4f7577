#pragma once
// The text form of the op log (spec/oplog.md): one JSON object per Change per line, for tests,
// scripting and debugging. The native file and the journal stay binary; this form is for people
// and scripts, so its reader is strict and says exactly which field of which line is wrong.

#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.hpp"
#include "ops/change.hpp"

namespace sm::format {

// One line of JSON, without a trailing newline (OPLOG-1 … OPLOG-4).
std::string change_to_json(const ops::Change& change);

// Parses one line. Every field is required and exactly typed, unknown fields are refused; the
// error (corrupt_data) names the field path, e.g. "ops[2].to[5]: …" (OPLOG-5). Never throws.
Result<ops::Change> change_from_json(std::string_view line);

// Reads a whole log; blank lines and lines starting with '#' are skipped. An error's context is
// the 1-based line number ("line 7"), so what() reads "line 7: ops[2].to[5]: …".
Result<std::vector<ops::Change>> read_oplog(std::istream& in);

// One line per change, each ended by '\n'.
void write_oplog(std::ostream& out, std::span<const ops::Change> changes);

}  // namespace sm::format
