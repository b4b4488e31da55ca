// SPDX-License-Identifier: MIT
// The firmware's log sink: "<N>component: message" lines on stderr, N the syslog priority
// (hal::LogLevel), which journald reads as the line's priority when lrnav runs as a service.
// Messages above the threshold (hal::Log::threshold) are dropped.
#pragma once

#include "hal/log.h"

namespace lrnav::fw {

class StderrLog final : public hal::Log {
 public:
  void write(hal::LogLevel level, const char* component, const char* message) override;
};

// "error", "warning", "notice", "info", "debug" -> the level; false for anything else.
bool parse_log_level(const char* name, hal::LogLevel& out);

}  // namespace lrnav::fw
