// SPDX-License-Identifier: MIT
// A log sink. Messages are formatted into a fixed buffer: no heap.
#pragma once

#include <cstdarg>
#include <cstdint>

namespace lrnav::hal {

// Numbers match syslog/journald priorities (the firmware prefixes lines with <N>).
enum class LogLevel : uint8_t { error = 3, warning = 4, notice = 5, info = 6, debug = 7 };

class Log {
 public:
  virtual ~Log() = default;
  virtual void write(LogLevel level, const char* component, const char* message) = 0;
  LogLevel threshold = LogLevel::info;
};

// printf-style helper: formats into a 256-byte stack buffer and calls log.write().
void logf(Log& log, LogLevel level, const char* component, const char* fmt, ...)
    __attribute__((format(printf, 4, 5)));

// A sink that drops everything (tests, tools that want silence).
class NullLog final : public Log {
 public:
  void write(LogLevel, const char*, const char*) override {}
};

}  // namespace lrnav::hal
