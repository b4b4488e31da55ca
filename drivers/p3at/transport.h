// SPDX-License-Identifier: MIT
// Byte links to a Pioneer controller: a serial port (termios, raw 8N1) or a TCP socket.
// Move-only descriptor owners; every call returns a Status and never blocks longer than its
// timeout. Host names are resolved once, at the first open(); reconnecting allocates nothing.
#pragma once

#include <netinet/in.h>
#include <sys/socket.h>

#include <cstddef>
#include <cstdint>

#include "core/status.h"
#include "drivers/os/unique_fd.h"
#include "drivers/p3at/port_spec.h"

namespace lrnav::p3at {

class Transport {
 public:
  virtual ~Transport() = default;
  virtual Status open() = 0;
  virtual void close() { fd_.reset(); }
  bool is_open() const { return fd_.valid(); }
  // Reads what has arrived, at most n bytes, waiting up to timeout_ms for the first one.
  // 0 bytes = nothing arrived. Errc::disconnected when the peer closed the link.
  Result<size_t> read(uint8_t* buf, size_t n, int timeout_ms);
  // Waits up to timeout_ms until input is readable; true if it is.
  bool wait_readable(int timeout_ms);
  // Writes all n bytes within timeout_ms or fails.
  Status write(const uint8_t* buf, size_t n, int timeout_ms = 100);
  // Waits until all written bytes left the host (serial), then switches the local rate.
  virtual Status set_baud(int /*baud*/) { return Errc::not_supported; }
  virtual bool is_serial() const { return false; }
  virtual const char* describe() const = 0;

 protected:
  virtual ssize_t write_some(const uint8_t* buf, size_t n);
  os::UniqueFd fd_;
};

class SerialTransport final : public Transport {
 public:
  SerialTransport(const char* device, int baud);
  Status open() override;
  Status set_baud(int baud) override;
  bool is_serial() const override { return true; }
  const char* describe() const override { return device_; }

 private:
  char device_[128] = {};
  int baud_ = 9600;
};

class TcpTransport final : public Transport {
 public:
  TcpTransport(const char* host, int port, int connect_timeout_ms = 1000);
  Status open() override;
  const char* describe() const override { return desc_; }

 protected:
  ssize_t write_some(const uint8_t* buf, size_t n) override;

 private:
  char host_[128] = {};
  char desc_[160] = {};
  int port_ = 0;
  int connect_timeout_ms_ = 1000;
  bool resolved_ = false;
  sockaddr_storage addr_{};
  socklen_t addr_len_ = 0;
};

// Monotonic clock in microseconds (CLOCK_MONOTONIC).
int64_t monotonic_us();

}  // namespace lrnav::p3at
