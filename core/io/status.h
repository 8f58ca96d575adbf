#pragma once
// Returned errors for bad input or configuration. A Status that is not ok
// carries one line that names the file, key or value at fault; the CLI prints
// it as is.

#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "core/io/check.h"

namespace trisense::core {

class [[nodiscard]] Status {
 public:
  Status() = default;
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !message_.has_value(); }
  // The one-line message; empty when ok().
  const std::string& message() const {
    static const std::string kEmpty;
    return message_ ? *message_ : kEmpty;
  }

 private:
  explicit Status(std::string message) : message_(std::move(message)) {}
  std::optional<std::string> message_;
};

// A value or the error that prevented it.
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : storage_(std::move(value)) {}      // NOLINT: implicit by design
  Expected(Status error) : storage_(std::move(error)) {  // NOLINT: implicit by design
    TS_CHECK(!std::get<Status>(storage_).ok()) << "Expected built from an ok Status";
  }

  bool ok() const { return std::holds_alternative<T>(storage_); }
  const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(storage_);
  }
  const T& value() const& {
    TS_CHECK(ok()) << "value() of an error: " << status().message();
    return std::get<T>(storage_);
  }
  T& value() & {
    TS_CHECK(ok()) << "value() of an error: " << status().message();
    return std::get<T>(storage_);
  }
  T&& value() && {
    TS_CHECK(ok()) << "value() of an error: " << status().message();
    return std::get<T>(std::move(storage_));
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<T, Status> storage_;
};

}  // namespace trisense::core

// Propagates a non-ok Status from an expression returning Status.
#define TS_RETURN_IF_ERROR(expr)                  \
  do {                                            \
    ::trisense::core::Status ts_status_ = (expr); \
    if (!ts_status_.ok()) return ts_status_;      \
  } while (0)
