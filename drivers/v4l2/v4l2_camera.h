// SPDX-License-Identifier: MIT
// hal::Camera over V4L2: negotiates a format from a preference list, streams through a small
// ring of memory-mapped buffers, and turns each buffer into a NavFrame straight from the
// mapping (frame_extractor.h). Faults are handled by a state machine (hal::CameraState):
//   closed --start()--> streaming
//   streaming --no frame within the timeout--> stalled   (Errc::timeout returned at once)
//   stalled --next_frame(): STREAMOFF/requeue/STREAMON--> streaming (after N stalls in a row: reopen)
//   streaming/stalled --ENODEV--> lost   (Errc::no_device returned at once)
//   lost --next_frame(), after backoff: reopen + renegotiate--> streaming
//   any --not a capture device, no acceptable format--> failed (retrying cannot fix it)
// Everything is allocated by start(); the per-frame path does no heap allocation.
#pragma once

#include <cstdint>

#include "core/decimate.h"
#include "drivers/v4l2/backoff.h"
#include "drivers/v4l2/device_offer.h"
#include "drivers/v4l2/format_choice.h"
#include "drivers/v4l2/frame_extractor.h"
#include "drivers/v4l2/v4l2_device.h"
#include "hal/camera.h"
#include "hal/clock.h"
#include "hal/log.h"

namespace lrnav::v4l2 {

struct V4l2Config {
  char device[96] = "/dev/video0";
  FormatRequest request{};             // preference list, size, rate
  uint32_t buffers = 4;                // ring size asked of VIDIOC_REQBUFS (2..kMaxBuffers)
  int32_t stall_timeout_ms = 200;      // used when next_frame() is given a negative timeout
  uint32_t stalls_before_reopen = 3;   // consecutive stalls a stream restart did not cure
  int64_t backoff_initial_us = 100'000;
  int64_t backoff_max_us = 2'000'000;
  DecimateMode mode = DecimateMode::pick;
  bool keep_full = false;              // keep the whole grey image too (full_image())

  // Copies path (false if it does not fit).
  bool set_device(const char* path);
};

// What was negotiated with the device.
struct StreamInfo {
  uint32_t fourcc = 0;
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t bytesperline = 0;
  uint32_t sizeimage = 0;
  Fraction interval{};   // as the device reports it after S_PARM (0/0 unknown)
  uint32_t colorspace = 0;    // V4L2_COLORSPACE_*, V4L2_YCBCR_ENC_*, V4L2_QUANTIZATION_* as set
  uint32_t ycbcr_enc = 0;
  uint32_t quantization = 0;
  uint32_t n_buffers = 0;
  ScaleFactor jpeg_scale{};
};

// Failure counters beyond hal::CameraStatus.
struct DriverCounters {
  uint32_t open_failures = 0;
  uint32_t reopens = 0;             // successful reopens after a loss
  uint32_t stream_restarts = 0;     // STREAMOFF/STREAMON cycles after a stall or stream error
  uint32_t buffer_errors = 0;       // buffers the kernel flagged V4L2_BUF_FLAG_ERROR
  uint32_t short_frames = 0;        // uncompressed buffers shorter than the format
  uint32_t ioctl_failures = 0;      // any other failed call while streaming
  uint32_t consecutive_stalls = 0;
};

class V4l2Camera final : public hal::Camera {
 public:
  V4l2Camera(V4l2Device& dev, hal::Clock& clock, hal::Log& log, const V4l2Config& cfg);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  Status start() override;
  void stop() override;
  Status next_frame(hal::CapturedFrame& out, int32_t timeout_ms) override;
  hal::CameraStatus status() const override { return status_; }

  // Opens the device and enumerates what it offers, without streaming (lrnav camera).
  Status probe();
  [[nodiscard]] const DeviceOffer& offer() const { return offer_; }
  [[nodiscard]] const StreamInfo& stream() const { return stream_; }
  [[nodiscard]] const DriverCounters& counters() const { return counters_; }
  [[nodiscard]] const V4l2Config& config() const { return cfg_; }
  // The whole grey image of the last frame (config keep_full), else an invalid view.
  [[nodiscard]] GreyView full_image() const { return extractor_.full_image(); }
  // The last failure's message (what the log got), "" if none.
  [[nodiscard]] const char* last_error() const { return error_; }

 private:
  Status open_and_enumerate();
  Status open_and_stream();
  Status configure_format();
  Status setup_buffers();
  Status queue_all();
  void close_device();
  Status restart_stream();
  Status recover_lost(int64_t deadline_us);
  Status on_lost(Status why, const char* during);
  Status on_failed(Status why);
  void set_state(hal::CameraState s);
  void fail_message(hal::LogLevel level, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
  Status requeue(uint32_t index);
  Status wait_and_dequeue(int64_t deadline_us, int32_t timeout_ms, bool just_reopened, v4l2_buffer& b);
  Status consume(const v4l2_buffer& b, hal::CapturedFrame& out);

  V4l2Device& dev_;
  hal::Clock& clock_;
  hal::Log& log_;
  V4l2Config cfg_;
  Backoff backoff_;
  DeviceOffer offer_{};
  StreamInfo stream_{};
  FrameExtractor extractor_{};
  hal::CameraStatus status_{};
  DriverCounters counters_{};
  Status last_failure_{};
  int64_t next_reopen_us_ = 0;
  bool streaming_ = false;  // STREAMON issued and not yet undone
  bool quiet_ = false;      // reopen attempts: failures go to the debug level
  char error_[1024] = {};
};

}  // namespace lrnav::v4l2
