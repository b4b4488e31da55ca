// SPDX-License-Identifier: MIT
#include "drivers/file/file_camera.h"

#include <cmath>

#include "drivers/file/frame_dir.h"

namespace lrnav::drv {

Status FileCamera::start() {
  error_.clear();
  if (!(cfg_.fps > 0.0 && std::isfinite(cfg_.fps))) {
    error_ = "file camera: fps must be positive";
    status_.state = hal::CameraState::failed;
    return Errc::invalid_argument;
  }
  if (Status s = list_frame_files(cfg_.dir, files_, error_); !s.ok()) {
    status_.state = hal::CameraState::failed;
    status_.last_errno = s.sys_errno;
    return s;
  }
  if (files_.empty()) {
    error_ = cfg_.dir + ": no image files (*.pgm, *.ppm, *.jpg, *.jpeg)";
    status_.state = hal::CameraState::failed;
    return Errc::not_supported;
  }
  next_ = 0;
  sequence_ = 0;
  status_.state = hal::CameraState::streaming;
  return {};
}

void FileCamera::stop() { status_.state = hal::CameraState::closed; }

Status FileCamera::next_frame(hal::CapturedFrame& out, int32_t) {
  if (status_.state != hal::CameraState::streaming) return Errc::bad_state;
  if (next_ >= files_.size()) {
    if (!cfg_.loop) {
      status_.state = hal::CameraState::closed;
      return Errc::disconnected;
    }
    next_ = 0;
  }
  last_file_ = files_[next_++];
  const uint32_t seq = sequence_++;
  out.sequence = seq;
  out.t_us = cfg_.t0_us + static_cast<int64_t>(std::llround(static_cast<double>(seq) * 1e6 / cfg_.fps));
  Status s = read_image(last_file_, NavFrame::kWidth, NavFrame::kHeight, scratch_, error_);
  if (s.ok()) {
    s = decimate(scratch_.view(), cfg_.mode, out.frame);
    if (!s.ok()) error_ = last_file_ + ": cannot decimate to the frame size";
  }
  if (!s.ok()) {
    ++status_.corrupt;
    return Errc::corrupt;
  }
  ++status_.frames;
  return {};
}

}  // namespace lrnav::drv
