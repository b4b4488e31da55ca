// SPDX-License-Identifier: MIT
// The camera of `[camera] device = "replay:DIR"`: the frames of a folder (drivers/file's
// FileCamera, in name order, over and over) delivered at the configured rate on the
// controller's clock, as a real camera would. For dry runs without a camera (and the
// end-to-end tests): everything downstream is the production path.
#pragma once

#include <string>

#include "drivers/file/file_camera.h"
#include "hal/camera.h"
#include "hal/clock.h"

namespace lrnav::fw {

class PacedReplayCamera final : public hal::Camera {
 public:
  PacedReplayCamera(const std::string& dir, double fps, hal::Clock& clock);
  Status start() override;
  void stop() override { cam_.stop(); }
  // Sleeps until the next frame is due (at most timeout_ms when that is positive; then
  // Errc::timeout), reads it, and stamps it with the clock's time.
  Status next_frame(hal::CapturedFrame& out, int32_t timeout_ms) override;
  hal::CameraStatus status() const override { return cam_.status(); }
  // What went wrong last (FileCamera's message), "" if nothing.
  const std::string& last_error() const { return cam_.last_error(); }

 private:
  drv::FileCamera cam_;
  hal::Clock& clock_;
  int64_t period_us_;
  int64_t next_due_us_ = 0;
};

}  // namespace lrnav::fw
