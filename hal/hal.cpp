// SPDX-License-Identifier: MIT
#include <cstdio>

#include "hal/base.h"
#include "hal/camera.h"
#include "hal/log.h"

namespace lrnav::hal {

const char* camera_state_name(CameraState s) {
  switch (s) {
    case CameraState::closed: return "closed";
    case CameraState::streaming: return "streaming";
    case CameraState::stalled: return "stalled";
    case CameraState::lost: return "lost";
    case CameraState::failed: return "failed";
  }
  return "unknown";
}

const char* base_state_name(BaseState s) {
  switch (s) {
    case BaseState::disconnected: return "disconnected";
    case BaseState::connecting: return "connecting";
    case BaseState::connected: return "connected";
    case BaseState::enabled: return "enabled";
    case BaseState::fault: return "fault";
    case BaseState::lost: return "lost";
  }
  return "unknown";
}

void logf(Log& log, LogLevel level, const char* component, const char* fmt, ...) {
  if (static_cast<uint8_t>(level) > static_cast<uint8_t>(log.threshold)) return;
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  log.write(level, component, buf);
}

}  // namespace lrnav::hal
