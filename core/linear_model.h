// SPDX-License-Identifier: MIT
// A calibrated linear model from a measure's raw value to a state quantity (chapter 5,
// eq. 5.8, used the other way round): state = gain * value + offset, with the residual
// variance of the fit in state units. Heading measures map a sub-pixel column to a
// heading in degrees (positive = turned right); distance measures map their raw value
// (tau in seconds, Jeffrey divergence or entropy difference in bits) to metres.
//
// Note for the heading helper (core/calibration.h): this is the struct the Kalman
// filter (core/kalman_filter.h) and the distance measures consume. Please hold the
// calibrated coefficients in it (one per MeasureId, core/measure_id.h) rather than in a
// second type; add fields if you need them, but keep {gain, offset, variance} as is.
#pragma once

namespace lrnav {

struct LinearModel {
  float gain = 1.0f;      // state units per raw unit
  float offset = 0.0f;    // state units
  float variance = 1.0f;  // residual variance of the fit, state units squared (> 0)

  constexpr float apply(float value) const { return gain * value + offset; }
};

}  // namespace lrnav
