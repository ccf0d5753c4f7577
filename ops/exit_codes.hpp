#pragma once
// The exit codes of spec/cli.md, and which one an error of each kind leads to: the CLI's process
// status and the code the Python module's exceptions carry (scenemark.Error.exit_code).

#include "model/error.hpp"

namespace sm::ops {

enum class ExitCode : int {
  ok = 0,
  internal_error = 1,
  usage = 2,
  io_error = 3,
  invalid_input = 4,
  conflict = 5,
  verification_failed = 6,
};

constexpr ExitCode exit_code_for(ErrorCode code) {
  switch (code) {
    case ErrorCode::io: return ExitCode::io_error;
    case ErrorCode::conflict: return ExitCode::conflict;
    case ErrorCode::invalid_argument:
    case ErrorCode::out_of_range:
    case ErrorCode::not_found:
    case ErrorCode::already_exists:
    case ErrorCode::precondition:
    case ErrorCode::not_empty:
    case ErrorCode::corrupt_data:
    case ErrorCode::unsupported: return ExitCode::invalid_input;
  }
  return ExitCode::internal_error;
}

}  // namespace sm::ops
