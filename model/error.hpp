#pragma once
// Errors that a caller must handle: bad files, bad ops from a log, bad arguments.
// Broken invariants are bugs and are asserted instead (see SM_ASSERT).

#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace sm {

enum class ErrorCode : std::uint8_t {
  invalid_argument,   // a value the caller passed is out of its domain
  out_of_range,       // an index names no entity
  not_found,          // an id names no entity
  already_exists,     // an id or name is taken
  precondition,       // the document is not in the state the op says it is in
  not_empty,          // deleting an entity that still owns others
  corrupt_data,       // a file or record failed a structural or checksum check
  io,                 // the operating system refused
  conflict,           // a merge or a concurrent writer
  unsupported,        // a valid request this version cannot serve
};

const char* to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::invalid_argument;
  std::string message;  // what is wrong, naming the offending entity
  std::string context;  // where: "change 12, op 3", "section mesh at offset 4096"

  Error() = default;
  Error(ErrorCode c, std::string m, std::string ctx = {}) : code(c), message(std::move(m)), context(std::move(ctx)) {}

  // Adds an outer location: "op 3" inside "change 12" reads "change 12: op 3".
  Error& within(const std::string& outer) {
    context = context.empty() ? outer : outer + ": " + context;
    return *this;
  }
  std::string what() const { return context.empty() ? message : context + ": " + message; }
};

// The value of a fallible computation, or the error that stopped it.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::in_place_index<0>, std::move(value)) {}
  Result(Error error) : state_(std::in_place_index<1>, std::move(error)) {}

  bool has_value() const { return state_.index() == 0; }
  explicit operator bool() const { return has_value(); }
  T& value() & { return std::get<0>(state_); }
  const T& value() const& { return std::get<0>(state_); }
  T&& value() && { return std::get<0>(std::move(state_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const Error& error() const { return std::get<1>(state_); }
  Error& error() { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

// Success, or the error that stopped the work.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), failed_(true) {}
  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return error_; }
  Error& error() { return error_; }

 private:
  Error error_;
  bool failed_ = false;
};

[[noreturn]] void assertion_failed(const char* expression, const char* file, int line, const std::string& detail);

}  // namespace sm

// Invariant checks that stay on in release builds: a broken invariant is a bug worth a clear report.
#define SM_ASSERT(cond, detail)                                                   \
  do {                                                                            \
    if (!(cond)) ::sm::assertion_failed(#cond, __FILE__, __LINE__, (detail));     \
  } while (false)

// Propagates the error of a Status or Result expression.
#define SM_TRY(expr)                                  \
  do {                                                \
    auto&& sm_try_result_ = (expr);                   \
    if (!sm_try_result_) return sm_try_result_.error(); \
  } while (false)
