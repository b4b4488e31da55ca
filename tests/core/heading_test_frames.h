// SPDX-License-Identifier: MIT
// Synthetic frames for the heading-measure tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "core/frame.h"

namespace lrnav::test {

template <int W, int H>
Frame<W, H> random_frame(std::mt19937& rng, int lo = 0, int hi = 255) {
  Frame<W, H> f;
  std::uniform_int_distribution<int> d(lo, hi);
  for (auto& p : f.px) p = static_cast<uint8_t>(d(rng));
  return f;
}

// A random 32x24 frame mirrored about the axis at column a (whole or half pixel): the right
// side copies the left (the symmetry and slice-sum tests' known answer).
inline Frame<32, 24> mirrored_frame(std::mt19937& rng, double a) {
  Frame<32, 24> f = random_frame<32, 24>(rng);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      const double m = 2 * a - x;
      if (m > x && m < 32) f.at(static_cast<int>(m), y) = f.at(x, y);
    }
  return f;
}

template <int W, int H>
Frame<W, H> uniform_frame(uint8_t v) {
  Frame<W, H> f;
  f.px.fill(v);
  return f;
}

inline uint8_t clamp8(double v) { return static_cast<uint8_t>(v < 0 ? 0 : v > 255 ? 255 : std::lround(v)); }

// A frame that depends only on the angle around (px, py): a fan of sectors, invariant under
// any zoom about that point (a perfect "vanishing point"). Sector boundaries avoid the
// vertical and horizontal directions. Optional Gaussian noise.
template <int W, int H>
Frame<W, H> fan_frame(double px, double py, std::mt19937* rng = nullptr, double noise = 0.0, int sectors = 7) {
  Frame<W, H> f;
  std::normal_distribution<double> n(0.0, noise > 0 ? noise : 1.0);
  const double kPi = 3.14159265358979323846;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      // Supersample 4x4 so that edges are anti-aliased like a rendered image.
      double acc = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double xx = x - 0.375 + 0.25 * sx, yy = y - 0.375 + 0.25 * sy;
          double a = std::atan2(yy - py, xx - px) + kPi + 0.3;  // 0.3 rad: boundaries off the axes
          int s = static_cast<int>(a / (2 * kPi) * sectors) % sectors;
          acc += 40.0 + 170.0 * ((s * 3) % sectors) / (sectors - 1);
        }
      double v = acc / 16.0;
      if (rng && noise > 0) v += n(*rng);
      f.at(x, y) = clamp8(v);
    }
  return f;
}

}  // namespace lrnav::test
