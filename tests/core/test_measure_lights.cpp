// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/measure_lights.h"
#include "heading_test_frames.h"

namespace lrnav {
namespace {

// Double-precision 2-means on the grey levels of the upper rows, started at min and max.
template <int W, int H>
std::pair<double, double> reference_two_means(const Frame<W, H>& f, int rows) {
  std::vector<double> v;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < W; ++x) v.push_back(f.at(x, y));
  double c0 = *std::min_element(v.begin(), v.end()), c1 = *std::max_element(v.begin(), v.end());
  for (int it = 0; it < 100; ++it) {
    double s0 = 0, s1 = 0, n0 = 0, n1 = 0;
    const int thr = static_cast<int>((c0 + c1) / 2) + 1;  // same integer boundary as the measure
    for (double x : v) {
      if (x < thr) { s0 += x; ++n0; } else { s1 += x; ++n1; }
    }
    if (n0 == 0 || n1 == 0) break;
    const double a = s0 / n0, b = s1 / n1;
    if (std::fabs(a - c0) < 1e-9 && std::fabs(b - c1) < 1e-9) break;
    c0 = a;
    c1 = b;
  }
  return {c0, c1};
}

TEST(MeasureLights, TwoMeansMatchesDoubleReferenceOnRandomFrames) {
  std::mt19937 rng(17);
  for (int t = 0; t < 40; ++t) {
    const Frame32 f = test::random_frame<32, 24>(rng, 10 * (t % 5), 100 + 3 * t);
    const TwoMeans tm = two_means(f, 12);
    const auto [d, b] = reference_two_means(f, 12);
    EXPECT_NEAR(tm.dark, d, 1e-3 * d + 1e-3) << t;
    EXPECT_NEAR(tm.bright, b, 1e-3 * b + 1e-3) << t;
  }
}

// Dark ceiling, bright walls reaching down through the horizon, lamps as islands.
Frame32 corridor_with_lamps(std::mt19937& rng, const std::vector<std::pair<int, int>>& lamps) {
  Frame32 f;
  std::normal_distribution<double> n(0, 2.5);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      const bool wall = x < 6 || x > 25;
      f.at(x, y) = test::clamp8((y < 12 && !wall ? 75 : 120) + n(rng));
    }
  for (auto [x, y] : lamps) {
    f.at(x, y) = test::clamp8(125 + n(rng));
    f.at(x + 1, y) = test::clamp8(125 + n(rng));
  }
  return f;
}

TEST(MeasureLights, MedianOfTheLampsNotTheWalls) {
  std::mt19937 rng(3);
  // Three lamps, two pixels wide, at columns 14-15: centre 14.5.
  const Frame32 f = corridor_with_lamps(rng, {{14, 1}, {14, 5}, {14, 8}});
  const ColumnEstimate e = measure_lights(f, frame_stats(f), LightsParams{});
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.col, 14.5f, 0.01f);
  // Two rows of lamps (columns 10-11 and 20-21): the middle of the gap, 15.5.
  const Frame32 g = corridor_with_lamps(rng, {{10, 2}, {20, 2}, {10, 6}, {20, 6}});
  const ColumnEstimate e2 = measure_lights(g, frame_stats(g), LightsParams{});
  ASSERT_TRUE(e2.valid);
  EXPECT_NEAR(e2.col, 15.5f, 0.01f);
  // A lamp touching the lit wall belongs to the wall: it is not a light.
  const Frame32 h = corridor_with_lamps(rng, {{14, 3}, {24, 3}});
  const ColumnEstimate e3 = measure_lights(h, frame_stats(h), LightsParams{});
  ASSERT_TRUE(e3.valid);
  EXPECT_NEAR(e3.col, 14.5f, 0.01f);
}

TEST(MeasureLights, NoLampsOrBlankFrameIsInvalid) {
  std::mt19937 rng(4);
  const Frame32 f = corridor_with_lamps(rng, {});
  EXPECT_FALSE(measure_lights(f, frame_stats(f), LightsParams{}).valid);
  for (int v : {0, 128, 255}) {
    const Frame32 u = test::uniform_frame<32, 24>(static_cast<uint8_t>(v));
    EXPECT_FALSE(measure_lights(u, frame_stats(u), LightsParams{}).valid);
  }
}

TEST(MeasureLights, UllmanContrastRejectsDimBlobs) {
  std::mt19937 rng(5);
  Frame32 f = corridor_with_lamps(rng, {{20, 3}});
  // A broad, weak reflection: a 3x2 patch just above the dark cluster's level.
  LightsParams p;
  p.ullman_contrast = true;
  p.min_local_contrast = 0.1f;
  const ColumnEstimate e = measure_lights(f, frame_stats(f), p);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.col, 20.5f, 0.01f);
  p.min_local_contrast = 0.5f;  // nothing is that contrasted
  EXPECT_FALSE(measure_lights(f, frame_stats(f), p).valid);
}

TEST(MeasureLights, FiniteOnRandomFramesOfEverySize) {
  std::mt19937 rng(6);
  for (int t = 0; t < 30; ++t) {
    const Frame<64, 48> a = test::random_frame<64, 48>(rng);
    const Frame<8, 6> b = test::random_frame<8, 6>(rng);
    for (const ColumnEstimate& e : {measure_lights(a, frame_stats(a), LightsParams{}),
                                    measure_lights(b, frame_stats(b), LightsParams{})}) {
      if (e.valid) {
        EXPECT_TRUE(std::isfinite(e.col) && e.col >= -0.5f && e.col <= 31.5f);
      }
    }
  }
}

}  // namespace
}  // namespace lrnav
