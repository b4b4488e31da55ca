// SPDX-License-Identifier: MIT
// Runs a blocking camera (V4L2, or the paced replay) on its own capture thread and hands the
// newest frame to the control loop without waiting. The controller polls its camera every
// tick with a zero timeout; a V4L2 camera treats every wait that ends without a frame as a
// stall and restarts the stream, so it must not be polled like that. Here the capture thread
// waits for frames with the driver's own stall timeout (next_frame(-1)), and next_frame()
// returns the latest frame once (Errc::busy while none is new; the stall, loss or failure
// code of the driver once when it reports one). status() is the driver's, as of its last
// call. No heap after start(): one frame slot under a mutex.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "hal/camera.h"

namespace lrnav::fw {

class ThreadedCamera final : public hal::Camera {
 public:
  explicit ThreadedCamera(hal::Camera& inner) : inner_(inner) {}
  ~ThreadedCamera() override { stop(); }
  ThreadedCamera(const ThreadedCamera&) = delete;
  ThreadedCamera& operator=(const ThreadedCamera&) = delete;

  // Starts the inner camera in the caller's thread (its errors come back here), then the
  // capture thread (with SIGTERM/SIGINT blocked: they belong to the control loop).
  Status start() override;
  // Stops the capture thread (at most one driver wait) and the inner camera.
  void stop() override;
  // timeout_ms > 0 waits that long for a new frame; 0 or less does not wait.
  Status next_frame(hal::CapturedFrame& out, int32_t timeout_ms) override;
  hal::CameraStatus status() const override;

 private:
  void run();

  hal::Camera& inner_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  mutable std::mutex mu_;
  std::condition_variable cv_;
  hal::CapturedFrame slot_{};
  bool fresh_ = false;
  Status pending_{};            // an error of the driver not yet handed out
  hal::CameraStatus status_{};  // the driver's status after its last call
  hal::CapturedFrame scratch_{};
};

}  // namespace lrnav::fw
