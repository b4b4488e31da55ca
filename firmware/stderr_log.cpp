// SPDX-License-Identifier: MIT
#include "firmware/stderr_log.h"

#include <cstdio>
#include <cstring>

namespace lrnav::fw {

void StderrLog::write(hal::LogLevel level, const char* component, const char* message) {
  if (static_cast<int>(level) > static_cast<int>(threshold)) return;
  // One fprintf per line: stderr is unbuffered, so a line is one write() and lines of
  // different threads do not interleave.
  std::fprintf(stderr, "<%d>%s: %s\n", static_cast<int>(level), component, message);
}

bool parse_log_level(const char* name, hal::LogLevel& out) {
  struct Entry {
    const char* name;
    hal::LogLevel level;
  };
  static constexpr Entry kLevels[] = {{"error", hal::LogLevel::error},   {"warning", hal::LogLevel::warning},
                                      {"notice", hal::LogLevel::notice}, {"info", hal::LogLevel::info},
                                      {"debug", hal::LogLevel::debug}};
  for (const Entry& e : kLevels) {
    if (name != nullptr && std::strcmp(name, e.name) == 0) {
      out = e.level;
      return true;
    }
  }
  return false;
}

}  // namespace lrnav::fw
