// sim/result.h — Result<T>: the error-returning convention at every Radiance API boundary.
//
// No exceptions cross an API boundary. A failure carries the process exit status it maps to (docs/RULES.md, "Exit statuses") and a one-line
// message meant for a human: what went wrong, where (file, byte offset, line), and what to do when that is obvious.
#pragma once
#include <string>
#include <utility>
#include <variant>

namespace rad {

// Exit statuses of the `radiance` command (docs/RULES.md, "Exit statuses"). Other tools rely on these numbers.
enum class Exit : int {
  Ok = 0,
  CheckFailed = 1,  // desync, image mismatch, threshold exceeded
  BadInput = 2,     // bad usage or bad input: nothing half-written
  Environment = 3,  // no Vulkan device, missing dependency
};

struct Error {
  Exit exit = Exit::BadInput;
  std::string message;
};

inline Error badInput(std::string message) { return {Exit::BadInput, std::move(message)}; }
inline Error environmentError(std::string message) { return {Exit::Environment, std::move(message)}; }
inline Error checkFailed(std::string message) { return {Exit::CheckFailed, std::move(message)}; }

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor): implicit by design
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result<void>: success carries nothing.
struct Success {};
using Status = Result<Success>;
inline Status success() { return Success{}; }

}  // namespace rad
