// SPDX-License-Identifier: MIT
// A hal::Camera that plays back a folder of image files (frame_dir.h) as NavFrames, for
// `lrnav replay` and the flight tests. Frame k has timestamp t0 + k / fps. A file that
// cannot be read or decoded makes next_frame() return Errc::corrupt for that frame (its
// message in last_error(); the frame's sequence number is used up, so the gap shows);
// after the last file next_frame() returns Errc::disconnected and the state is closed.
#pragma once

#include <string>
#include <vector>

#include "core/decimate.h"
#include "drivers/file/image_file.h"
#include "hal/camera.h"

namespace lrnav::drv {

struct FileCameraConfig {
  std::string dir;
  double fps = 4.0;
  int64_t t0_us = 0;
  DecimateMode mode = DecimateMode::pick;
  bool loop = false;  // start again after the last file
};

class FileCamera final : public hal::Camera {
 public:
  explicit FileCamera(FileCameraConfig cfg) : cfg_(std::move(cfg)) {}
  // Lists the folder; Errc::io when it is missing, Errc::not_supported when it holds no frames.
  Status start() override;
  void stop() override;
  Status next_frame(hal::CapturedFrame& out, int32_t timeout_ms) override;
  hal::CameraStatus status() const override { return status_; }

  const std::string& last_error() const { return error_; }
  const std::vector<std::string>& files() const { return files_; }
  // Path of the file the last next_frame() call read (or tried to).
  const std::string& last_file() const { return last_file_; }

 private:
  FileCameraConfig cfg_;
  std::vector<std::string> files_;
  size_t next_ = 0;
  uint32_t sequence_ = 0;
  hal::CameraStatus status_{};
  std::string error_, last_file_;
  GreyImage scratch_;
};

}  // namespace lrnav::drv
