// SPDX-License-Identifier: MIT
// A fixed-size 8-bit grey frame. Its size is a compile-time parameter so that every
// measure is written for any resolution (the firmware uses 32x24; the resolution study
// of section 8.6 instantiates 64x48, 16x12 and 8x6 as well).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace lrnav {

template <int W, int H>
struct Frame {
  static_assert(W >= 4 && H >= 4, "frames smaller than 4x4 carry no structure");
  static_assert(W * H <= 65535, "histogram counts are uint16_t: at most 65535 pixels");
  static constexpr int kWidth = W;
  static constexpr int kHeight = H;
  static constexpr int kPixels = W * H;

  std::array<uint8_t, static_cast<size_t>(W * H)> px{};

  constexpr uint8_t at(int x, int y) const { return px[static_cast<size_t>(y * W + x)]; }
  constexpr uint8_t& at(int x, int y) { return px[static_cast<size_t>(y * W + x)]; }
  constexpr const uint8_t* row(int y) const { return px.data() + y * W; }
  constexpr uint8_t* row(int y) { return px.data() + y * W; }
};

#ifndef LRNAV_FRAME_W
#define LRNAV_FRAME_W 32
#endif
#ifndef LRNAV_FRAME_H
#define LRNAV_FRAME_H 24
#endif

// The frame size the firmware (HAL, drivers, controller) runs at.
using NavFrame = Frame<LRNAV_FRAME_W, LRNAV_FRAME_H>;
using Frame32 = Frame<32, 24>;
static_assert(sizeof(Frame32) == 768, "32x24 frame is 768 bytes, no padding");

// A read-only view of a grey source image in someone else's memory (a V4L2 buffer, a
// decoded JPEG, a PGM file). pixel_step is the distance in bytes between horizontally
// adjacent samples: 1 for GREY, 2 for the Y samples of YUYV, 3 for the first channel of RGB.
struct GreyView {
  const uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride = 0;      // bytes from one row to the next
  int pixel_step = 1;  // bytes from one sample to the next in a row

  constexpr uint8_t at(int x, int y) const {
    return data[static_cast<ptrdiff_t>(y) * stride + static_cast<ptrdiff_t>(x) * pixel_step];
  }
  constexpr bool valid() const {
    return data != nullptr && width > 0 && height > 0 && pixel_step > 0 &&
           stride >= (width - 1) * pixel_step + 1;
  }
};

}  // namespace lrnav
