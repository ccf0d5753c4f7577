// libFuzzer target: the text op log (spec/oplog.md). The input is given to change_from_json as
// one line and to read_oplog as a whole stream; both answer bad text with an error, never a crash,
// an exception or an allocation the text's size does not justify. Run with oplog.dict.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <string_view>

#include "format/oplog.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_oplog: %s\n", what);
  __builtin_trap();
}

// OPLOG-6 on what the reader accepts: writing it and reading that back is a fixed point. Text,
// not Change, is compared, because a NaN read from "NaN" is not equal to itself.
void check_round_trip(const sm::ops::Change& change) {
  const std::string line = sm::format::change_to_json(change);
  auto again = sm::format::change_from_json(line);
  if (!again) {
    std::fprintf(stderr, "line: %s\nerror: %s\n", line.c_str(), again.error().what().c_str());
    fail("a written change does not read back");
  }
  if (sm::format::change_to_json(*again) != line) fail("a written change reads back as a different change");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  auto change = sm::format::change_from_json(text);
  if (change) check_round_trip(*change);
  else if (change.error().message.empty()) fail("an error without a message");

  std::istringstream in{std::string(text)};
  auto log = sm::format::read_oplog(in);
  if (log) {
    for (const auto& c : *log) check_round_trip(c);
  } else if (log.error().message.empty()) {
    fail("an error without a message");
  }
  return 0;
}
