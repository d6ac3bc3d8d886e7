// Error handling, tier two of three (STYLE.md): bad data and files come back as an Error with a message that
// names the file, the position and what was wrong. Programmer errors are asserts; only apps turn an Error
// into one line on stderr and exit code 2.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace krajina {

struct Error {
  std::string message;  // one line: "<file>: <position>: <what was wrong>"
};

// A value or an Error. A minimal std::expected (C++23) for C++20.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit on purpose, like std::expected
  Result(Error error) : v_(std::move(error)) {}  // NOLINT

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & {
    assert(ok());
    return std::get<0>(v_);
  }
  const T& value() const& {
    assert(ok());
    return std::get<0>(v_);
  }
  T&& value() && {
    assert(ok());
    return std::get<0>(std::move(v_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    assert(!ok());
    return std::get<1>(v_);
  }

 private:
  std::variant<T, Error> v_;
};

// For operations that return nothing but may fail.
struct Ok {};
using Status = Result<Ok>;

}  // namespace krajina
