// SPDX-License-Identifier: MIT
// Synthetic frames for the distance-measure, gate and no-heap tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "core/frame.h"

namespace lrnav::testing {

// A smooth textured pattern seen at magnification `scale` about the image centre: pixel
// (i, j) shows the pattern at ((i - cx) / scale, (j - cy) / scale), in 32-pixel units so that
// every frame size sees the same scene. Moving towards a plane by the ratio Z1/Z2 multiplies
// the magnification by Z1/Z2.
template <int W, int H>
Frame<W, H> zoomed_pattern(double scale) {
  Frame<W, H> f;
  const double cx = 0.5 * (W - 1), cy = 0.5 * (H - 1);
  const double unit = 32.0 / W;  // pattern units per pixel
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const double u = (i - cx) * unit / scale, v = (j - cy) * unit / scale;
      const double val = 128.0 + 45.0 * std::sin(0.55 * u + 0.9) * std::cos(0.45 * v - 0.3) +
                         30.0 * std::sin(0.31 * u - 0.37 * v + 2.0) + 15.0 * std::cos(0.8 * v + 0.2 * u);
      const double c = std::round(val < 0 ? 0 : (val > 255 ? 255 : val));
      f.at(i, j) = static_cast<uint8_t>(c);
    }
  }
  return f;
}

template <int W, int H>
Frame<W, H> uniform_frame(uint8_t v) {
  Frame<W, H> f;
  f.px.fill(v);
  return f;
}

// Uniform grey with Gaussian noise of sigma (clamped to 0..255).
template <int W, int H>
Frame<W, H> noisy_uniform(uint8_t v, double sigma, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  Frame<W, H> f;
  for (auto& p : f.px) {
    const double x = std::round(v + n(rng));
    p = static_cast<uint8_t>(x < 0 ? 0 : (x > 255 ? 255 : x));
  }
  return f;
}

template <int W, int H>
Frame<W, H> random_frame(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, 255);
  Frame<W, H> f;
  for (auto& p : f.px) p = static_cast<uint8_t>(d(rng));
  return f;
}

}  // namespace lrnav::testing
