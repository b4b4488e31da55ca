// SPDX-License-Identifier: MIT
// What every heading measure of chapter 3 returns: a sub-pixel column of the corridor's
// centre in 32-pixel image coordinates (pixel i's centre is i, whatever the frame size),
// whether it is valid, and a confidence in [0, 1] used to weight the fusion.
#pragma once

namespace lrnav {

struct ColumnEstimate {
  float col = 0.0f;         // 32-pixel image coordinates; meaningful only when valid
  float confidence = 0.0f;  // 0 (no information) .. 1 (sharp, unambiguous peak)
  bool valid = false;
};

// Converts a column of a W-pixel-wide frame (pixel centre at i) to 32-pixel coordinates.
template <int W>
constexpr float to_col32(float col_w) {
  return (col_w + 0.5f) * (32.0f / static_cast<float>(W)) - 0.5f;
}

// Sub-pixel offset in (-0.5, 0.5) of the vertex of the parabola through three samples
// around a discrete extremum at the middle one (0 when the samples are flat).
constexpr float parabolic_offset(float left, float mid, float right) {
  const float den = left - 2.0f * mid + right;
  if (den == 0.0f) return 0.0f;
  float d = 0.5f * (left - right) / den;
  if (d > 0.5f) d = 0.5f;
  if (d < -0.5f) d = -0.5f;
  return d;
}

}  // namespace lrnav
