// SPDX-License-Identifier: MIT
// The systemd notification protocol (sd_notify(3)) without libsystemd: one datagram per
// message to the AF_UNIX socket named by $NOTIFY_SOCKET (a path, or '@' for the abstract
// namespace). Outside systemd ($NOTIFY_SOCKET unset) every call is a successful no-op.
#pragma once

#include <cstdint>

#include "core/status.h"
#include "drivers/os/unique_fd.h"

namespace lrnav::os {

class SdNotifier {
 public:
  SdNotifier() = default;
  // Reads $NOTIFY_SOCKET and $WATCHDOG_USEC/$WATCHDOG_PID. Fails (invalid_argument) only
  // when $NOTIFY_SOCKET is set but malformed; io when the socket cannot be created.
  Status open();
  bool enabled() const { return fd_.valid(); }
  // Watchdog keep-alive interval the service should use (half of WatchdogSec), 0 if none.
  int64_t watchdog_interval_us() const { return watchdog_us_ / 2; }

  Status send(const char* message);  // raw "KEY=VALUE\n..." message
  Status ready() { return send("READY=1"); }
  Status stopping() { return send("STOPPING=1"); }
  Status watchdog() { return send("WATCHDOG=1"); }
  Status status(const char* text);   // STATUS=<text>

 private:
  UniqueFd fd_;
  char path_[108] = {};
  int path_len_ = 0;
  int64_t watchdog_us_ = 0;
};

}  // namespace lrnav::os
