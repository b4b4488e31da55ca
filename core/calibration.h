// SPDX-License-Identifier: MIT
// The calibration of one camera (chapter 5, eqs. 5.8-5.12): for each of the eight measures
// a linear model with its residual variance, and the filter's dynamic noise.
//  - Heading measures (MeasureId::col_*): the measure's column is first turned into an
//    angle by the pinhole model, psi(c) = atan((cx - c) / f) in degrees, cx = 15.5,
//    f = 16 / tan(hfov / 2) (32-pixel coordinates; positive = robot turned right); the
//    model then maps psi to the heading: heading = gain * psi + offset (defaults 1, 0).
//    This replaces the dissertation's psi(x) = alpha x (section 3.1) by the exact pinhole
//    angle, so the fitted gain stays near 1 whatever the field of view.
//  - Distance measures (MeasureId::dist_*): metres = gain * raw + offset, raw being tau
//    times speed for TTC (already metres), the Jeffrey divergence or the entropy difference.
// Text format (docs/algorithms/calibration.md): one `key = value` per line, '#' comments,
// blank lines ignored, keys `hfov_deg`, `<measure>.gain|offset|variance|rel_sd`,
// `filter.<name>`. Unknown keys, malformed numbers, non-finite values, non-positive
// variances and duplicate keys are rejected with the line number.
// Parsing works on an in-memory buffer (the core does no I/O); reading the file is the
// caller's (firmware) business.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/linear_model.h"
#include "core/measure_id.h"
#include "core/status.h"

namespace lrnav {

// The filter's tunables that depend on the camera and the robot (Table 5.1 defaults).
struct FilterNoise {
  // Kalman filter (core/kalman_filter.h, KalmanParams): dynamic noise of eq. 5.12 and the
  // initial state's spread. The drive sets' heading wanders by about 1 deg per frame, far
  // more than Table 5.1's 0.03 deg/s per sqrt(s); the values here are fitted by calibrate.
  float sigma_u_theta = 4.0f;   // random heading acceleration, deg/s per sqrt(s)
  float sigma_u_d = 0.05f;      // random change of the closing speed, m/s per sqrt(s)
  float sigma_w_theta = 0.0f;   // random walk of the heading itself, deg per sqrt(s)
  float sigma_w_d = 0.1f;       // random walk of the distance itself, m per sqrt(s)
  float d0_m = 30.0f;           // initial distance to the end (start far: end-wall TTC)
  float sd_theta0 = 10.0f;      // deg
  float sd_d0 = 10.0f;          // m
  float sd_d_dot0 = 0.02f;      // m/s
  float speed_sd = 0.02f;       // odometry speed fed to d_dot, m/s
  float gate_sigma = 0.0f;      // filter's innovation gate (0: off; fusion rejects outliers)
  float huber_k = 2.0f;         // filter's Huber weighting of innovations (0: off)
  // Fusion (core/perception.h): a heading measure further than outlier_sigma of its own
  // sigmas (at least outlier_floor_deg) from the weighted median is dropped for the frame.
  float outlier_sigma = 2.5f;
  float outlier_floor_deg = 4.0f;
};

struct Calibration {
  float hfov_deg = 56.0f;
  std::array<LinearModel, kMeasures> model{};
  // Relative noise per measure (KalmanParams::rel_sd): R = variance + (rel_sd * value)^2.
  std::array<float, kMeasures> rel_sd{};
  FilterNoise filter{};

  const LinearModel& operator[](MeasureId m) const { return model[index_of(m)]; }
  LinearModel& operator[](MeasureId m) { return model[index_of(m)]; }
};

// The built-in defaults for a 56 degree camera (the same values as
// firmware/calibration/default-56deg.cal, which tests/perception checks stay in step).
Calibration default_calibration();

struct CalibrationError {
  int line = 0;            // 1-based line of the problem, 0 when not tied to a line
  const char* what = "";   // static text naming the problem
};

// Parses text[0..len). On failure returns Errc::invalid_argument and fills err; out is then
// unspecified. Keys not given keep the values out had on entry (start from the defaults).
Status parse_calibration(const char* text, size_t len, Calibration& out, CalibrationError& err);

// Writes the calibration as text (the format above). Returns the number of characters
// written, or 0 when cap is too small (4096 is always enough).
size_t write_calibration(const Calibration& c, char* buf, size_t cap);

// Pinhole angle in degrees of a column in 32-pixel coordinates (positive = the column lies
// left of the centre, i.e. the robot is turned right of it).
float pinhole_heading_deg(float col32, float hfov_deg);

}  // namespace lrnav
