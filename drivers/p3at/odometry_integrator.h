// SPDX-License-Identifier: MIT
// Pose from the SIP's wrapping counters. x and y are 15-bit counters in distance units
// (1 mm on current P3AT firmware, 0.465 mm on older firmware): each step is the shortest
// signed difference modulo 2^15, so the pose is integrated across any number of wraps.
// theta is 4096 units per turn. The first SIP seeds the pose with the counters read as
// signed 15-bit values, so x forward and theta CCW come out as the controller reports them.
// Pure: no OS, no heap.
#pragma once

#include <cstdint>

namespace lrnav::p3at {

// Shortest signed difference b - a between two 15-bit counter values.
int32_t wrap15_delta(uint16_t a, uint16_t b);
// A 15-bit counter read as a signed value in [-16384, 16383].
int32_t signed15(uint16_t v);

class OdometryIntegrator {
 public:
  explicit OdometryIntegrator(double distance_unit_mm = 1.0) : unit_mm_(distance_unit_mm) {}
  void set_distance_unit_mm(double u) { unit_mm_ = u; }
  void reset() { seeded_ = false; x_mm_ = y_mm_ = 0.0; }
  // Feeds one SIP's counters; returns false (pose unchanged) for a step longer than
  // max_step_mm, which no real base moves in 100 ms: a corrupted packet.
  bool update(uint16_t x_raw, uint16_t y_raw, int16_t th_raw, double max_step_mm = 1000.0);
  double x_m() const { return x_mm_ / 1000.0; }
  double y_m() const { return y_mm_ / 1000.0; }
  double theta_rad() const { return theta_rad_; }  // in (-pi, pi]
  bool seeded() const { return seeded_; }

 private:
  double unit_mm_;
  bool seeded_ = false;
  uint16_t last_x_ = 0, last_y_ = 0;
  double x_mm_ = 0.0, y_mm_ = 0.0, theta_rad_ = 0.0;
};

}  // namespace lrnav::p3at
