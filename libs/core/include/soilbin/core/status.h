// Status and Result<T>: how soilbin reports expected failures.
//
// Expected failures (a file that cannot be read, a cell that is not a number, a table with a
// missing column, data that cannot support a computation) are returned, never thrown: a function
// that can fail returns Status or Result<T>. The message is for a human and names the place of the
// problem (file, line, column, row, frame) and what was expected there. Broken internal invariants
// are not expected failures; they use SOILBIN_CHECK (check.h).
//
// main() maps a non-OK status to exit code 1 (see cli.h); usage errors map to 2.
#ifndef SOILBIN_CORE_STATUS_H_
#define SOILBIN_CORE_STATUS_H_

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "soilbin/core/check.h"

namespace soilbin {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // The caller passed a value outside the contract (bad option, bad range).
  kNotFound,            // A file, column, channel or key that should exist does not.
  kIoError,             // Reading or writing failed at the operating-system level.
  kParseError,          // Input text is malformed (the message names line and column).
  kDataError,           // Input is well-formed but its values cannot be used (NaN, zero divisor).
  kFailedPrecondition,  // The computation cannot run in the current state (too few points).
  kUnimplemented,       // A recognised but unsupported input (e.g. Dewesoft's native .dxd).
  kInternal,            // Something that should not happen, reported instead of aborting.
};

const char* ToString(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK.
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // "parse error: runs.csv:12:3: expected a number, found 'abc'".
  std::string ToString() const;

  // Returns a copy whose message is prefixed by `context` and ": " (e.g. the file name).
  Status WithContext(std::string_view context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgumentError(std::string m) {
  return Status(StatusCode::kInvalidArgument, std::move(m));
}
inline Status NotFoundError(std::string m) { return Status(StatusCode::kNotFound, std::move(m)); }
inline Status IoError(std::string m) { return Status(StatusCode::kIoError, std::move(m)); }
inline Status ParseError(std::string m) { return Status(StatusCode::kParseError, std::move(m)); }
inline Status DataError(std::string m) { return Status(StatusCode::kDataError, std::move(m)); }
inline Status FailedPreconditionError(std::string m) {
  return Status(StatusCode::kFailedPrecondition, std::move(m));
}
inline Status UnimplementedError(std::string m) {
  return Status(StatusCode::kUnimplemented, std::move(m));
}
inline Status InternalError(std::string m) { return Status(StatusCode::kInternal, std::move(m)); }

// Result<T> holds either a value or a non-OK Status.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}        // NOLINT: implicit by design.
  Result(Status status) : data_(std::move(status)) {  // NOLINT: implicit by design.
    SOILBIN_CHECK(!std::get<Status>(data_).ok()) << "Result constructed from an OK Status";
  }

  bool ok() const { return std::holds_alternative<T>(data_); }
  const Status& status() const {
    static const Status kOkStatus;
    return ok() ? kOkStatus : std::get<Status>(data_);
  }

  const T& value() const& {
    SOILBIN_CHECK(ok()) << "value() on an error Result: " << status().ToString();
    return std::get<T>(data_);
  }
  T& value() & {
    SOILBIN_CHECK(ok()) << "value() on an error Result: " << status().ToString();
    return std::get<T>(data_);
  }
  T&& value() && {
    SOILBIN_CHECK(ok()) << "value() on an error Result: " << status().ToString();
    return std::get<T>(std::move(data_));
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace soilbin

#define SOILBIN_STATUS_CONCAT_INNER_(a, b) a##b
#define SOILBIN_STATUS_CONCAT_(a, b) SOILBIN_STATUS_CONCAT_INNER_(a, b)

// Returns from the enclosing function if `expr` (a Status) is not OK.
#define SOILBIN_RETURN_IF_ERROR(expr)                  \
  do {                                                 \
    ::soilbin::Status soilbin_status_ = (expr);        \
    if (!soilbin_status_.ok()) return soilbin_status_; \
  } while (false)

// `SOILBIN_ASSIGN_OR_RETURN(auto x, MakeX());` declares x from a Result, or returns its error.
#define SOILBIN_ASSIGN_OR_RETURN(lhs, expr) \
  SOILBIN_ASSIGN_OR_RETURN_IMPL_(SOILBIN_STATUS_CONCAT_(soilbin_result_, __LINE__), lhs, expr)
#define SOILBIN_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                   \
  if (!tmp.ok()) return tmp.status();                  \
  lhs = std::move(tmp).value()

#endif  // SOILBIN_CORE_STATUS_H_
