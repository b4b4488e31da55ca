// SPDX-License-Identifier: MIT
#include "drivers/p3at/odometry_integrator.h"

#include <cmath>

namespace lrnav::p3at {

int32_t wrap15_delta(uint16_t a, uint16_t b) {
  int32_t d = (static_cast<int32_t>(b & 0x7FFF) - static_cast<int32_t>(a & 0x7FFF)) & 0x7FFF;
  if (d >= 0x4000) d -= 0x8000;
  return d;
}

int32_t signed15(uint16_t v) {
  const int32_t u = v & 0x7FFF;
  return u >= 0x4000 ? u - 0x8000 : u;
}

bool OdometryIntegrator::update(uint16_t x_raw, uint16_t y_raw, int16_t th_raw, double max_step_mm) {
  constexpr double kPi = 3.14159265358979323846;
  const double th = static_cast<double>(th_raw) * (2.0 * kPi / 4096.0);
  if (!seeded_) {
    x_mm_ = signed15(x_raw) * unit_mm_;
    y_mm_ = signed15(y_raw) * unit_mm_;
    seeded_ = true;
  } else {
    const double dx = wrap15_delta(last_x_, x_raw) * unit_mm_;
    const double dy = wrap15_delta(last_y_, y_raw) * unit_mm_;
    if (std::abs(dx) > max_step_mm || std::abs(dy) > max_step_mm) return false;
    x_mm_ += dx;
    y_mm_ += dy;
  }
  last_x_ = x_raw;
  last_y_ = y_raw;
  theta_rad_ = std::remainder(th, 2.0 * kPi);
  if (theta_rad_ <= -kPi) theta_rad_ += 2.0 * kPi;
  return true;
}

}  // namespace lrnav::p3at
