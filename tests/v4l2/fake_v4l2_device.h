// SPDX-License-Identifier: MIT
// A scripted stand-in for the kernel under V4l2Camera: it answers the ioctls from a table of
// formats, hands out frames made by a generator, and can be told to stall, to disappear
// (ENODEV) and to come back, so the driver's state machine is tested without a camera.
#pragma once

#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "drivers/v4l2/device_offer.h"
#include "drivers/v4l2/v4l2_device.h"
#include "hal/clock.h"

namespace lrnav::v4l2::testing {

struct FakeFormat {
  uint32_t fourcc = 0;
  std::string description;
  uint32_t flags = 0;
  std::vector<std::pair<uint32_t, uint32_t>> sizes;  // discrete sizes
  std::vector<Fraction> intervals;                    // offered for every size
};

// Fills dst (capacity cap) with frame number seq of the current format; returns bytesused.
using FrameGenerator = std::function<size_t(const v4l2_pix_format& fmt, uint32_t seq, uint8_t* dst, size_t cap)>;

class FakeV4l2Device final : public V4l2Device {
 public:
  // --- what the fake device is ---
  std::string card = "fake camera";
  uint32_t caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  std::vector<FakeFormat> formats;
  uint32_t bytesperline_pad = 0;   // extra bytes per row for uncompressed formats
  uint32_t max_buffers = 8;        // REQBUFS grants at most this many
  FrameGenerator generator;        // default: a horizontal ramp (see fill_default)

  // --- faults ---
  bool present = true;             // false: open() -> ENOENT, any call on an open fd -> ENODEV
  int stalls = 0;                  // the next N wait_readable() calls time out
  hal::ManualClock* clock = nullptr;  // if set, a wait that times out moves it by the timeout
  std::deque<bool> error_flags;    // per dequeued frame: set V4L2_BUF_FLAG_ERROR

  // --- what happened ---
  int opens = 0, closes = 0, stream_ons = 0, stream_offs = 0, qbufs = 0, dqbufs = 0, s_parms = 0;
  uint32_t requested_buffers = 0;
  v4l2_pix_format current{};
  Fraction current_interval{1, 30};
  bool streaming = false;
  uint32_t sequence = 0;

  void unplug() { present = false; }
  void plug() { present = true; }

  Status open(const char* path) override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return open_; }
  Status query_capability(v4l2_capability& cap) override;
  Status enum_format(v4l2_fmtdesc& desc) override;
  Status enum_frame_size(v4l2_frmsizeenum& size) override;
  Status enum_frame_interval(v4l2_frmivalenum& ival) override;
  Status set_format(v4l2_format& fmt) override;
  Status get_stream_parm(v4l2_streamparm& parm) override;
  Status set_stream_parm(v4l2_streamparm& parm) override;
  Status request_buffers(v4l2_requestbuffers& req) override;
  Status query_buffer(v4l2_buffer& buf) override;
  Status queue_buffer(v4l2_buffer& buf) override;
  Status dequeue_buffer(v4l2_buffer& buf) override;
  Status stream_on() override;
  Status stream_off() override;
  Status map_buffer(uint32_t index, uint32_t offset, uint32_t length) override;
  void unmap_buffers() override;
  [[nodiscard]] const uint8_t* buffer_data(uint32_t index) const override;
  [[nodiscard]] size_t buffer_length(uint32_t index) const override;
  Status wait_readable(int32_t timeout_ms) override;

  // The default generator: pixel (x, y) of the luma plane is (x + 2y) & 0xff; YUYV chroma 0x80.
  static size_t fill_default(const v4l2_pix_format& fmt, uint32_t seq, uint8_t* dst, size_t cap);

 private:
  Status check() const;
  const FakeFormat* find(uint32_t fourcc) const;
  bool open_ = false;
  std::vector<std::vector<uint8_t>> buffers_;
  std::vector<bool> mapped_;
  std::deque<uint32_t> queued_;
};

// Formats as a typical USB webcam offers them.
FakeFormat make_format(uint32_t fourcc, std::vector<std::pair<uint32_t, uint32_t>> sizes,
                       std::vector<Fraction> intervals = {{1, 30}, {1, 15}});

}  // namespace lrnav::v4l2::testing
