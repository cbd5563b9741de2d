// Errors without exceptions: every call of this API that can fail returns a Result, either
// a value or an Error whose message says what went wrong, where (file and line, setting)
// and what to do. Nothing in the API throws.
#pragma once

#include <cstdlib>
#include <string>
#include <utility>
#include <variant>

namespace sparsebody::api {

enum class ErrorCode {
  invalid_argument,  // a setting or argument out of range
  model,             // a weight file that cannot be read or is not a valid model
  device_log,        // a device log that cannot be read or has a malformed line
  calibration,       // the samples do not show a person to measure (too short, too still)
  no_ticks,          // no instant is covered by all three devices
};

struct Error {
  ErrorCode code = ErrorCode::invalid_argument;
  std::string message;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const noexcept { return state_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  // Preconditions, as for std::optional's operator*: value() only when ok(), error() only
  // when not. A violation stops the program at once (std::abort) rather than read garbage.
  T& value() & noexcept { return *checked<T>(); }
  const T& value() const& noexcept { return *checked<T>(); }
  T&& value() && noexcept { return std::move(*checked<T>()); }
  T* operator->() noexcept { return checked<T>(); }
  const T* operator->() const noexcept { return checked<T>(); }
  T& operator*() & noexcept { return *checked<T>(); }
  const T& operator*() const& noexcept { return *checked<T>(); }
  const Error& error() const noexcept { return *checked<Error>(); }

 private:
  template <class U>
  U* checked() noexcept {
    U* p = std::get_if<U>(&state_);
    if (p == nullptr) std::abort();
    return p;
  }
  template <class U>
  const U* checked() const noexcept {
    const U* p = std::get_if<U>(&state_);
    if (p == nullptr) std::abort();
    return p;
  }

  std::variant<T, Error> state_;
};

struct Ok {};
using Status = Result<Ok>;

}  // namespace sparsebody::api
