// SPDX-License-Identifier: MIT
// What a V4L2 capture device offers: its identity, capabilities, and every format with its
// frame sizes and frame intervals, enumerated once at open into fixed-capacity pools
// (no heap). Used to choose a format and to tell the user what is there.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/status.h"

namespace lrnav::v4l2 {

class V4l2Device;

struct Fraction {
  uint32_t num = 0;
  uint32_t den = 0;
};

struct SizeOffer {
  uint32_t width = 0;        // discrete size, or the minimum of a stepwise range
  uint32_t height = 0;
  uint32_t max_width = 0;    // stepwise/continuous ranges only
  uint32_t max_height = 0;
  uint32_t step_width = 0;
  uint32_t step_height = 0;
  bool stepwise = false;
  uint16_t first_interval = 0;  // into DeviceOffer::intervals
  uint16_t n_intervals = 0;
};

struct FormatOffer {
  uint32_t fourcc = 0;
  uint32_t flags = 0;        // V4L2_FMT_FLAG_*
  char description[32] = {};
  uint16_t first_size = 0;   // into DeviceOffer::sizes
  uint16_t n_sizes = 0;
};

struct DeviceOffer {
  static constexpr size_t kMaxFormats = 64;
  static constexpr size_t kMaxSizes = 256;
  static constexpr size_t kMaxIntervals = 1024;

  char driver[16] = {};
  char card[32] = {};
  char bus_info[32] = {};
  uint32_t capabilities = 0;  // device_caps where the driver reports them, else capabilities
  std::array<FormatOffer, kMaxFormats> formats{};
  std::array<SizeOffer, kMaxSizes> sizes{};
  std::array<Fraction, kMaxIntervals> intervals{};
  uint16_t n_formats = 0;
  uint16_t n_sizes = 0;
  uint16_t n_intervals = 0;
  bool truncated = false;  // a pool filled up; the rest was not listed

  void clear();
  const FormatOffer* find(uint32_t fourcc) const;
};

// Fills offer from VIDIOC_QUERYCAP, ENUM_FMT, ENUM_FRAMESIZES and ENUM_FRAMEINTERVALS.
// Errors of QUERYCAP and ENUM_FMT are returned; a device that cannot enumerate sizes or
// intervals for a format is recorded with none (the format may still be set).
Status enumerate_device(V4l2Device& dev, DeviceOffer& offer);

// Capture-capable: V4L2_CAP_VIDEO_CAPTURE and V4L2_CAP_STREAMING.
bool is_streaming_capture(uint32_t caps);

// Appends "GREY 640x480 320x240; YUYV ..." (at most max_sizes sizes per format) to buf.
void describe_formats(const DeviceOffer& offer, char* buf, size_t size, int max_sizes = 4);

}  // namespace lrnav::v4l2
