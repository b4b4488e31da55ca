// SPDX-License-Identifier: MIT
#include "firmware/replay_camera.h"

#include <cmath>

namespace lrnav::fw {

namespace {
drv::FileCameraConfig file_config(const std::string& dir, double fps) {
  drv::FileCameraConfig c;
  c.dir = dir;
  c.fps = fps;
  c.loop = true;
  return c;
}
}  // namespace

PacedReplayCamera::PacedReplayCamera(const std::string& dir, double fps, hal::Clock& clock)
    : cam_(file_config(dir, fps)),
      clock_(clock),
      period_us_(fps > 0.0 && std::isfinite(fps) ? static_cast<int64_t>(std::llround(1e6 / fps)) : 0) {}

Status PacedReplayCamera::start() {
  if (Status s = cam_.start(); !s) return s;
  next_due_us_ = clock_.now_us() + period_us_;
  return {};
}

Status PacedReplayCamera::next_frame(hal::CapturedFrame& out, int32_t timeout_ms) {
  if (cam_.status().state != hal::CameraState::streaming) return Errc::bad_state;
  const int64_t now = clock_.now_us();
  if (timeout_ms > 0 && next_due_us_ - now > int64_t{timeout_ms} * 1000) {
    clock_.sleep_until_us(now + int64_t{timeout_ms} * 1000);
    return Errc::timeout;
  }
  clock_.sleep_until_us(next_due_us_);
  next_due_us_ += period_us_;
  const int64_t after = clock_.now_us();
  if (next_due_us_ <= after) next_due_us_ = after + period_us_;  // fell behind: no burst
  const Status s = cam_.next_frame(out, timeout_ms);
  out.t_us = after;
  return s;
}

}  // namespace lrnav::fw
