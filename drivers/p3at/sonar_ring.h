// SPDX-License-Identifier: MIT
// Geometry of the Pioneer 3-AT sonar ring: 8 front and 8 rear transducers, numbered as the
// SIP numbers them. Positions in mm from the centre of rotation (x forward, y left), heading
// of each disc in degrees CCW from forward. Source: the P3-AT robot parameter file shipped
// with ARIA (params/p3at.p, "SonarUnit" lines), which agrees with the P3-AT operations
// manual's sonar figure. See docs/hardware-base.md.
#pragma once

#include <array>

#include "hal/base.h"

namespace lrnav::p3at {

struct SonarMount {
  int x_mm, y_mm, heading_deg;
};

inline constexpr std::array<SonarMount, 16> kP3atSonarRing{{
    {147, 136, 90},    {193, 119, 50},    {227, 79, 30},     {245, 27, 10},
    {245, -27, -10},   {227, -79, -30},   {193, -119, -50},  {147, -136, -90},
    {-144, -136, -90}, {-189, -119, -130}, {-223, -79, -150}, {-241, -27, -170},
    {-241, 27, 170},   {-223, 79, 150},   {-189, 119, 130},  {-144, 136, 90},
}};
static_assert(kP3atSonarRing.size() == static_cast<size_t>(hal::kMaxSonars));

inline hal::SonarPose p3at_sonar_pose(int i) {
  if (i < 0 || i >= static_cast<int>(kP3atSonarRing.size())) return {};
  const SonarMount& m = kP3atSonarRing[static_cast<size_t>(i)];
  return {static_cast<float>(m.x_mm) / 1000.0f, static_cast<float>(m.y_mm) / 1000.0f,
          static_cast<float>(m.heading_deg)};
}

}  // namespace lrnav::p3at
