#include "model/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace sm {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid_argument: return "invalid argument";
    case ErrorCode::out_of_range: return "out of range";
    case ErrorCode::not_found: return "not found";
    case ErrorCode::already_exists: return "already exists";
    case ErrorCode::precondition: return "precondition failed";
    case ErrorCode::not_empty: return "not empty";
    case ErrorCode::corrupt_data: return "corrupt data";
    case ErrorCode::io: return "i/o error";
    case ErrorCode::conflict: return "conflict";
    case ErrorCode::unsupported: return "unsupported";
  }
  return "unknown error";
}

void assertion_failed(const char* expression, const char* file, int line, const std::string& detail) {
  std::fprintf(stderr, "scenemark: internal error: %s failed at %s:%d: %s\n", expression, file, line, detail.c_str());
  std::abort();
}

}  // namespace sm
