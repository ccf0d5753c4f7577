#pragma once
// JSON text → nlohmann DOM for the interchange readers (format/ only), bounded and positioned:
// nesting is limited (hostile input can nest millions of levels), a duplicate key is kept as
// the later value but reported (or refused, as the op log does), and a syntax error names the
// byte offset. One top-level array
// of integers can be captured straight into a vector instead of the DOM: ScanNet's segIndices
// holds one entry per vertex, which as DOM nodes would cost ten times its text.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.hpp"
#include "model/huge_allocator.hpp"

namespace sm::format {

struct JsonDocument {
  nlohmann::json root;
  model::HugeVector<std::int64_t> captured;   // the captured array's entries, in order
  bool captured_present = false;              // the captured key was there (as an array)
  std::size_t captured_strings = 0;           // entries given as strings of digits (accepted)
  std::vector<std::string> duplicate_keys;    // "segGroups[3].label": later value kept
};

struct JsonLimits {
  std::size_t max_depth = 64;          // containers open at once
  bool reject_duplicate_keys = false;  // a repeated key stops the parse ("a.b: duplicate field "c"")
};

// Parses `text`; `capture_key` (may be empty) names a key of the root object whose array of
// integers goes to `captured`. Errors are corrupt_data with context "<source>: byte <n>" (just
// "byte <n>" without a source) for syntax, and name the path for limits ("a[2]: nesting deeper
// than 64 levels").
Result<JsonDocument> parse_json(std::string_view text, const std::string& source, std::string_view capture_key = {},
                                const JsonLimits& limits = {});

// "<source>: <path>" for messages about one entry.
std::string json_where(const std::string& source, const std::string& path);

}  // namespace sm::format
