// SPDX-License-Identifier: MIT
// What each distance-to-end measure of chapter 4 returns: a raw value in the measure's own
// units and whether it is valid. A calibrated LinearModel (core/linear_model.h) maps a valid
// value to metres; the Kalman filter (core/kalman_filter.h) does that mapping itself.
#pragma once

#include <cstdint>

#include "core/frame.h"

namespace lrnav {

struct DistanceMeasure {
  float value = 0.0f;  // raw value; meaningful only when valid
  bool valid = false;
};

// A frame carries distance information only when its grey levels span at least this range
// and it is neither black nor saturated (the render set's noise alone spans ~15 levels).
inline constexpr int kDistanceMinRange = 24;

template <int W, int H>
constexpr bool distance_informative(const Frame<W, H>& f) {
  int lo = 255, hi = 0;
  for (uint8_t v : f.px) {
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
  }
  return hi - lo >= kDistanceMinRange;
}

}  // namespace lrnav
