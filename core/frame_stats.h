// SPDX-License-Identifier: MIT
// Grey-level statistics of a frame, and the test every measure applies first: a black,
// saturated or uniform frame (a blank wall, a covered lens) carries no heading or distance
// information, so the measures report invalid instead of picking an arbitrary column.
#pragma once

#include <cstdint>

#include "core/frame.h"

namespace lrnav {

struct FrameStats {
  uint8_t min = 0;
  uint8_t max = 0;
  float mean = 0.0f;
};

// A frame is informative when its grey-level range spans at least this many levels
// (the render set's sensor noise is sigma = 2.5, so noise alone spans about 15 levels).
inline constexpr int kMinInformativeRange = 24;

template <int W, int H>
constexpr FrameStats frame_stats(const Frame<W, H>& f) {
  FrameStats s;
  uint32_t lo = 255, hi = 0, sum = 0;
  for (uint8_t v : f.px) {
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
    sum += v;
  }
  s.min = static_cast<uint8_t>(lo);
  s.max = static_cast<uint8_t>(hi);
  s.mean = static_cast<float>(sum) / static_cast<float>(W * H);
  return s;
}

constexpr bool informative(const FrameStats& s) {
  return static_cast<int>(s.max) - static_cast<int>(s.min) >= kMinInformativeRange;
}

// Contrast-normalised quantisation into Bins levels: the frame's [min, max] range is
// spread over all bins, so an auto-exposed dim frame uses as many bins as a bright one.
template <int Bins>
struct Quantiser {
  static_assert(Bins >= 2 && Bins <= 256);
  int lo = 0;
  int range = 256;
  constexpr explicit Quantiser(const FrameStats& s)
      : lo(s.min), range(static_cast<int>(s.max) - static_cast<int>(s.min) + 1) {}
  constexpr uint8_t operator()(uint8_t v) const {
    return static_cast<uint8_t>((static_cast<int>(v) - lo) * Bins / range);
  }
};

}  // namespace lrnav
