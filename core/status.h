// SPDX-License-Identifier: MIT
// Error codes and a small result type: the core reports failure as values, never by throwing.
#pragma once

#include <cstdint>
#include <utility>

namespace lrnav {

enum class Errc : uint8_t {
  ok = 0,
  invalid_argument,  // a caller passed something out of range or malformed
  io,                // an input/output call failed (see sys_errno)
  timeout,           // nothing arrived within the allowed time
  no_device,         // the device is missing or disappeared
  not_supported,     // the device or input offers nothing we accept
  corrupt,           // data arrived but failed a check (checksum, decoder)
  busy,              // try again later
  overflow,          // fixed capacity exceeded
  disconnected,      // link lost
  bad_state,         // call not valid in the current state
};

const char* errc_name(Errc e);

struct Status {
  Errc code = Errc::ok;
  int sys_errno = 0;  // positive errno where an OS call failed, else 0

  constexpr Status() = default;
  constexpr Status(Errc c, int e = 0) : code(c), sys_errno(e) {}  // NOLINT(google-explicit-constructor)
  [[nodiscard]] constexpr bool ok() const { return code == Errc::ok; }
  constexpr explicit operator bool() const { return ok(); }
};

// Value-or-error. T must be default constructible (fixed-size values are).
template <class T>
class Result {
 public:
  constexpr Result(T v) : value_(std::move(v)) {}     // NOLINT(google-explicit-constructor)
  constexpr Result(Status s) : status_(s) {}          // NOLINT(google-explicit-constructor)
  constexpr Result(Errc c, int e = 0) : status_(c, e) {}
  [[nodiscard]] constexpr bool ok() const { return status_.ok(); }
  constexpr explicit operator bool() const { return ok(); }
  [[nodiscard]] constexpr Status status() const { return status_; }
  constexpr const T& value() const { return value_; }
  constexpr T& value() { return value_; }
  constexpr const T& operator*() const { return value_; }
  constexpr T& operator*() { return value_; }
  constexpr const T* operator->() const { return &value_; }
  constexpr T* operator->() { return &value_; }

 private:
  T value_{};
  Status status_{};
};

}  // namespace lrnav
