#pragma once
// The error text of a Result or Status, or "" when it holds a value: for test messages.

#include <string>

namespace sm::testing {

template <typename R>
std::string error_text(const R& r) {
  if constexpr (requires { r.has_value(); })
    return r.has_value() ? std::string() : r.error().what();
  else
    return r.ok() ? std::string() : r.error().what();
}

}  // namespace sm::testing
