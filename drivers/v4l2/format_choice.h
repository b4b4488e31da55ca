// SPDX-License-Identifier: MIT
// Which format, size and frame interval to ask a device for: the first format of the
// preference list that the device offers at a size no smaller than the frame, at the
// offered size nearest the requested one, and the offered rate nearest the requested one.
#pragma once

#include <array>
#include <cstdint>

#include "core/frame.h"
#include "core/status.h"
#include "drivers/v4l2/device_offer.h"
#include "drivers/v4l2/fourcc.h"

namespace lrnav::v4l2 {

inline constexpr int kMaxPreferences = 4;

struct FormatRequest {
  std::array<uint32_t, kMaxPreferences> formats{kFourccGrey, kFourccYuyv, kFourccMjpeg, 0};
  int n_formats = 3;
  uint32_t width = 640;   // preferred capture size (the dissertation's camera: 640x480)
  uint32_t height = 480;
  uint32_t min_width = static_cast<uint32_t>(NavFrame::kWidth);  // never below the frame
  uint32_t min_height = static_cast<uint32_t>(NavFrame::kHeight);
  double fps = 30.0;      // 0: keep the device's rate
};

struct FormatChoice {
  uint32_t fourcc = 0;
  uint32_t width = 0;
  uint32_t height = 0;
  Fraction interval{};        // 0/0 when the device lists no intervals for the size
};

// Errc::not_supported when no preferred format is offered at an acceptable size;
// Errc::invalid_argument when the request itself is malformed.
Result<FormatChoice> choose_format(const DeviceOffer& offer, const FormatRequest& req);

// Of the intervals listed for a size, the one whose rate is nearest fps (0/0 if none).
Fraction choose_interval(const DeviceOffer& offer, const SizeOffer& size, double fps);

// Comma-separated preference list ("GREY,YUYV,MJPG") into buf.
void describe_preferences(const FormatRequest& req, char* buf, int size);

}  // namespace lrnav::v4l2
