// SPDX-License-Identifier: MIT
#include "drivers/sim/sim_camera.h"

#include <algorithm>
#include <cmath>

namespace lrnav::sim {

SimCamera::SimCamera(Renderer& renderer, SimBase& base, hal::Clock& clock, double fps)
    : renderer_(renderer), base_(base), clock_(clock),
      period_us_(static_cast<int64_t>(std::llround(1e6 / std::clamp(fps, 1.0, 1000.0)))) {}

Status SimCamera::start() {
  status_.state = hal::CameraState::streaming;
  next_us_ = clock_.now_us();
  return {};
}

void SimCamera::stop() { status_.state = hal::CameraState::closed; }

Status SimCamera::next_frame(hal::CapturedFrame& out, int32_t timeout_ms) {
  if (status_.state != hal::CameraState::streaming) return Errc::bad_state;
  const int64_t now = clock_.now_us();
  // Too late for some captures: they were overwritten.
  if (now - next_us_ >= period_us_) {
    const int64_t missed = (now - next_us_) / period_us_;
    next_us_ += missed * period_us_;
    sequence_ += static_cast<uint32_t>(missed);
  }
  const int64_t deadline = now + static_cast<int64_t>(std::max<int32_t>(timeout_ms, 0)) * 1000;
  if (next_us_ > deadline) {
    clock_.sleep_until_us(deadline);
    ++status_.stalls;
    return Errc::timeout;
  }
  clock_.sleep_until_us(next_us_);
  base_.advance_to(next_us_);
  const Pose& p = base_.truth();
  const double yaw = p.yaw_deg * 3.14159265358979323846 / 180.0;
  const double fwd = renderer_.camera().forward_m;
  last_pose_ = Pose{p.x_m + fwd * std::sin(yaw), p.z_m + fwd * std::cos(yaw), p.yaw_deg};
  renderer_.render(last_pose_.x_m, last_pose_.z_m, last_pose_.yaw_deg, out.frame);
  out.t_us = next_us_;
  out.sequence = sequence_++;
  last_ = out;
  next_us_ += period_us_;
  ++status_.frames;
  return {};
}

}  // namespace lrnav::sim
