// Result<T>: a value or an error message. Errors cross module boundaries as values; only app/ prints.
// Messages name the file and the element at fault, e.g. "Fox.glb: accessors/12: count x stride exceeds
// bufferViews/3 (9600 > 9216 bytes)".
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace tangible {

struct Error {
  Error() = default;
  // Spelled out (not an aggregate) so that Error("...") also compiles where parenthesised aggregate
  // initialisation is missing (clang before 16, which the sanitizer build uses).
  explicit Error(std::string m) : message(std::move(m)) {}
  std::string message;
};

template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Error error) : error_(std::move(error.message)) {}  // NOLINT

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const std::string& error() const { return error_; }

  T& value() & { assert(ok()); return *value_; }
  const T& value() const& { assert(ok()); return *value_; }
  T&& value() && { assert(ok()); return std::move(*value_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::optional<T> value_;
  std::string error_;
};

// Result<void>: success or an error message.
template <>
class Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error.message)), failed_(true) {}  // NOLINT
  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const std::string& error() const { return error_; }

 private:
  std::string error_;
  bool failed_ = false;
};

using Status = Result<void>;

}  // namespace tangible
