// SPDX-License-Identifier: MIT
// A simulated camera behind hal::Camera: renders the world from the simulated base's pose at
// a fixed frame rate on the given clock. next_frame() waits on the clock for the next capture
// time (a ManualClock simply jumps there), or reports Errc::timeout when it is further away
// than the timeout. Frames that the caller was too late for are dropped, as a real driver
// whose queue overflowed would, and show up as sequence gaps.
#pragma once

#include <cstdint>

#include "drivers/sim/render.h"
#include "drivers/sim/sim_base.h"
#include "hal/camera.h"
#include "hal/clock.h"

namespace lrnav::sim {

class SimCamera final : public hal::Camera {
 public:
  SimCamera(Renderer& renderer, SimBase& base, hal::Clock& clock, double fps = 30.0);

  Status start() override;
  void stop() override;
  Status next_frame(hal::CapturedFrame& out, int32_t timeout_ms) override;
  hal::CameraStatus status() const override { return status_; }

  int64_t period_us() const { return period_us_; }
  // The last frame delivered and the true camera pose it was rendered from (simulator side:
  // recording simulated data sets with exact truth, never an input to the controller).
  const hal::CapturedFrame& last_frame() const { return last_; }
  const Pose& last_camera_pose() const { return last_pose_; }

 private:
  Renderer& renderer_;
  SimBase& base_;
  hal::Clock& clock_;
  int64_t period_us_;
  int64_t next_us_ = 0;
  uint32_t sequence_ = 0;
  hal::CameraStatus status_{};
  hal::CapturedFrame last_{};
  Pose last_pose_{};
};

}  // namespace lrnav::sim
