// SPDX-License-Identifier: MIT
// HAL fakes for the controller-level tests (tests/explore/test_controller.cpp,
// tests/faults/test_faults.cpp): a camera that delivers a frame on every call unless told to
// stall, and a base that obeys its last velocity command as a unicycle while enabled and
// talking. Their public fields are the knobs the tests turn (faults, bumpers, battery).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hal/base.h"
#include "hal/camera.h"
#include "hal/clock.h"

namespace lrnav::fakes {

class FakeCamera final : public hal::Camera {
 public:
  explicit FakeCamera(hal::Clock& c) : clock_(c) {}
  Status start() override { st_.state = hal::CameraState::streaming; return {}; }
  void stop() override { st_.state = hal::CameraState::closed; }
  // A moving pattern (the gate sees the entropy change), or Errc::timeout while stalled.
  Status next_frame(hal::CapturedFrame& out, int32_t) override {
    if (stall) { ++st_.stalls; return Errc::timeout; }
    for (size_t i = 0; i < out.frame.px.size(); ++i) out.frame.px[i] = static_cast<uint8_t>((i * 37 + seq_) & 0xff);
    out.t_us = clock_.now_us();
    out.sequence = seq_++;
    ++st_.frames;
    return {};
  }
  hal::CameraStatus status() const override { return st_; }
  bool stall = false;
  hal::CameraStatus st_{};

 private:
  hal::Clock& clock_;
  uint32_t seq_ = 0;
};

class FakeBase final : public hal::Base {
 public:
  Status open() override { state = hal::BaseState::connected; return {}; }
  void close() override { state = hal::BaseState::disconnected; }
  Status enable_motors(bool on) override { motors = on; if (on) state = hal::BaseState::enabled; return {}; }
  Status command_velocity(float v, float w) override { v_ = v; w_ = w; ++commands; return {}; }
  // Integrates the last command while enabled; a silent base neither moves nor answers.
  Status update(int64_t now) override {
    const double dt = odo.t_us > 0 ? static_cast<double>(now - odo.t_us) * 1e-6 : 0.0;
    const bool moving = motors && !silent && state == hal::BaseState::enabled;
    odo.v_mps = moving ? v_ : 0.0f;
    odo.w_radps = moving ? w_ : 0.0f;
    odo.theta_rad += odo.w_radps * dt;
    odo.x_m += odo.v_mps * dt * std::cos(odo.theta_rad);
    odo.y_m += odo.v_mps * dt * std::sin(odo.theta_rad);
    if (!silent) last_rx = now;
    odo.t_us = now;
    return {};
  }
  hal::Odometry odometry() const override { return odo; }
  hal::BaseStatus status() const override {
    hal::BaseStatus s;
    s.state = state;
    s.motors_enabled = motors;
    s.last_rx_us = last_rx;
    s.battery_v = battery_v;
    s.stall_left = stall_left;
    s.bumpers = bumpers;
    return s;
  }
  float v_ = 0.0f, w_ = 0.0f;
  int commands = 0;
  bool silent = false;
  bool motors = false;
  int64_t last_rx = 0;
  float battery_v = 12.8f;
  bool stall_left = false;
  uint8_t bumpers = 0;
  hal::BaseState state = hal::BaseState::disconnected;
  hal::Odometry odo{};
};

}  // namespace lrnav::fakes
