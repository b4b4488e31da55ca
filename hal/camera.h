// SPDX-License-Identifier: MIT
// The camera as the controller sees it: a source of NavFrames with timestamps.
// Implementations: drivers/v4l2 (real cameras), drivers/sim (simulated world),
// drivers/file (replay of recorded frames).
#pragma once

#include <cstdint>

#include "core/frame.h"
#include "core/status.h"

namespace lrnav::hal {

enum class CameraState : uint8_t {
  closed,     // not opened, or stopped
  streaming,  // frames arrive
  stalled,    // no frame within the timeout; the driver is restarting the stream
  lost,       // the device disappeared; the driver is reopening it with backoff
  failed,     // gave up: a configuration error that retrying cannot fix
};

const char* camera_state_name(CameraState s);

struct CameraStatus {
  CameraState state = CameraState::closed;
  uint32_t frames = 0;     // frames delivered
  uint32_t stalls = 0;     // timeouts reported
  uint32_t corrupt = 0;    // frames dropped because they failed to decode
  uint32_t restarts = 0;   // stream restarts and reopens
  int last_errno = 0;      // last OS error, 0 if none
};

struct CapturedFrame {
  NavFrame frame{};
  int64_t t_us = 0;        // capture time on the controller's clock (monotonic µs)
  uint32_t sequence = 0;   // driver sequence number; gaps are dropped frames
};

class Camera {
 public:
  virtual ~Camera() = default;
  // Opens the device if needed and starts streaming.
  virtual Status start() = 0;
  virtual void stop() = 0;
  // Waits at most timeout_ms for the next frame. Errc::timeout on a stall (reported at
  // once, so the controller can stop the robot); the driver recovers by itself.
  virtual Status next_frame(CapturedFrame& out, int32_t timeout_ms) = 0;
  virtual CameraStatus status() const = 0;
};

}  // namespace lrnav::hal
