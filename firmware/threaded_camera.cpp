// SPDX-License-Identifier: MIT
#include "firmware/threaded_camera.h"

#include <pthread.h>
#include <signal.h>

#include <chrono>

namespace lrnav::fw {

Status ThreadedCamera::start() {
  if (running_.load()) return Errc::bad_state;
  if (Status s = inner_.start(); !s) {
    std::lock_guard<std::mutex> lock(mu_);
    status_ = inner_.status();
    return s;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    fresh_ = false;
    pending_ = {};
    status_ = inner_.status();
  }
  running_.store(true);
  // The capture thread inherits the signal mask: block the control loop's signals there.
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGINT);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  thread_ = std::thread([this] { run(); });
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return {};
}

void ThreadedCamera::run() {
  while (running_.load()) {
    const Status s = inner_.next_frame(scratch_, -1);
    std::lock_guard<std::mutex> lock(mu_);
    status_ = inner_.status();
    if (s) {
      slot_ = scratch_;
      fresh_ = true;
    } else {
      pending_ = s;
      if (status_.state == hal::CameraState::failed || status_.state == hal::CameraState::closed) {
        // Retrying cannot help (or the source ended): stop calling the driver.
        cv_.notify_all();
        break;
      }
    }
    cv_.notify_all();
  }
}

void ThreadedCamera::stop() {
  const bool was = running_.exchange(false);
  if (thread_.joinable()) thread_.join();
  if (was) inner_.stop();
  std::lock_guard<std::mutex> lock(mu_);
  status_ = inner_.status();
  fresh_ = false;
}

Status ThreadedCamera::next_frame(hal::CapturedFrame& out, int32_t timeout_ms) {
  std::unique_lock<std::mutex> lock(mu_);
  if (!fresh_ && pending_.ok() && timeout_ms > 0)
    cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [this] { return fresh_ || !pending_.ok(); });
  if (fresh_) {
    out = slot_;
    fresh_ = false;
    return {};
  }
  if (!pending_.ok()) {
    const Status s = pending_;
    pending_ = {};
    return s;
  }
  return Errc::busy;
}

hal::CameraStatus ThreadedCamera::status() const {
  std::lock_guard<std::mutex> lock(mu_);
  return status_;
}

}  // namespace lrnav::fw
