// SPDX-License-Identifier: MIT
// Time-to-collision (eq. 4.1): known answers on synthetic expansions, a double-precision
// reference of the direct estimate, and invalid results on frames without information.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/measure_ttc.h"
#include "tests/core/distance_test_frames.h"

namespace lrnav {
namespace {

using testing::zoomed_pattern;

// Reference of eq. 4.1 with the 2x2x2 cube derivatives, in double, written from the
// equation (not from the implementation's integer form).
template <int W, int H>
double reference_c(const Frame<W, H>& a, const Frame<W, H>& b) {
  double gg = 0, ge = 0;
  for (int j = 0; j + 1 < H; ++j) {
    for (int i = 0; i + 1 < W; ++i) {
      auto e = [&](const Frame<W, H>& f, int di, int dj) { return static_cast<double>(f.at(i + di, j + dj)); };
      const double ex = 0.25 * ((e(a, 1, 0) - e(a, 0, 0)) + (e(a, 1, 1) - e(a, 0, 1)) + (e(b, 1, 0) - e(b, 0, 0)) +
                                (e(b, 1, 1) - e(b, 0, 1)));
      const double ey = 0.25 * ((e(a, 0, 1) - e(a, 0, 0)) + (e(a, 1, 1) - e(a, 1, 0)) + (e(b, 0, 1) - e(b, 0, 0)) +
                                (e(b, 1, 1) - e(b, 1, 0)));
      const double et = 0.25 * ((e(b, 0, 0) - e(a, 0, 0)) + (e(b, 1, 0) - e(a, 1, 0)) + (e(b, 0, 1) - e(a, 0, 1)) +
                                (e(b, 1, 1) - e(a, 1, 1)));
      const double x = i + 0.5 - 0.5 * (W - 1), y = j + 0.5 - 0.5 * (H - 1);
      const double g = x * ex + y * ey;
      gg += g * g;
      ge += g * et;
    }
  }
  return -ge / gg;
}

template <int W, int H>
void expect_known_tau(double ratio, double tolerance) {
  // Approaching a plane from Z1 to Z2 = Z1 / ratio in dt: tau from the current frame is
  // Z2 / ((Z1 - Z2) / dt) = dt / (ratio - 1).
  const float dt = 0.25f;
  const auto prev = zoomed_pattern<W, H>(1.0);
  const auto cur = zoomed_pattern<W, H>(ratio);
  const DistanceMeasure m = measure_ttc(prev, cur, dt);
  ASSERT_TRUE(m.valid) << W << "x" << H << " ratio " << ratio;
  const double expected = dt / (ratio - 1.0);
  EXPECT_NEAR(m.value, expected, tolerance * expected) << W << "x" << H << " ratio " << ratio;
}

TEST(MeasureTtc, PureExpansionGivesItsTau32) {
  for (double ratio : {1.01, 1.02, 1.05, 1.1}) expect_known_tau<32, 24>(ratio, 0.06);
}

TEST(MeasureTtc, PureExpansionGivesItsTauAtEverySize) {
  expect_known_tau<64, 48>(1.05, 0.06);
  expect_known_tau<16, 12>(1.05, 0.10);
  expect_known_tau<8, 6>(1.1, 0.25);  // 8x6 barely samples the pattern
}

TEST(MeasureTtc, RefinementFixesLargeExpansions) {
  // A 20% expansion (two metres from the end at 0.4 m per frame step) is far outside the
  // small-motion regime of eq. 4.1: the direct estimate is off, the refined one is not.
  const auto prev = zoomed_pattern<32, 24>(1.0);
  const auto cur = zoomed_pattern<32, 24>(1.2);
  TtcParams direct;
  direct.refine = 0;
  const DistanceMeasure d0 = measure_ttc(prev, cur, 1.0f, direct);
  const DistanceMeasure d2 = measure_ttc(prev, cur, 1.0f);
  ASSERT_TRUE(d0.valid);
  ASSERT_TRUE(d2.valid);
  const double expected = 1.0 / 0.2;
  EXPECT_LT(std::fabs(d2.value - expected), std::fabs(d0.value - expected));
  EXPECT_NEAR(d2.value, expected, 0.08 * expected);
}

TEST(MeasureTtc, DirectEstimateMatchesDoubleReference) {
  TtcParams direct;
  direct.refine = 0;
  int checked = 0;
  for (uint32_t seed = 1; seed <= 200; ++seed) {
    // Random frames, or an expanding texture with random noise added: any sign of C.
    Frame<32, 24> a, b;
    if (seed % 2 == 0) {
      a = testing::random_frame<32, 24>(seed);
      b = testing::random_frame<32, 24>(seed + 1000);
      for (size_t k = 0; k < b.px.size(); ++k) b.px[k] = static_cast<uint8_t>((3 * a.px[k] + b.px[k]) / 4);
    } else {
      a = zoomed_pattern<32, 24>(1.0);
      b = zoomed_pattern<32, 24>(1.0 + 0.002 * (seed % 20));
      const auto na = testing::random_frame<32, 24>(seed), nb = testing::random_frame<32, 24>(seed + 500);
      for (size_t k = 0; k < a.px.size(); ++k) {
        a.px[k] = static_cast<uint8_t>((7 * a.px[k] + na.px[k]) / 8);
        b.px[k] = static_cast<uint8_t>((7 * b.px[k] + nb.px[k]) / 8);
      }
    }
    const double c = reference_c(a, b);
    const DistanceMeasure m = measure_ttc(a, b, 0.5f, direct);
    const double tau = (1.0 / c - 0.5) * 0.5;
    if (c > 0 && tau > 0 && tau <= direct.max_tau_s) {
      ASSERT_TRUE(m.valid) << seed;
      EXPECT_NEAR(m.value, tau, 1e-4 * tau) << seed;
      ++checked;
    } else {
      EXPECT_FALSE(m.valid) << seed;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(MeasureTtc, ZoomedPairMatchesDoubleReference) {
  TtcParams direct;
  direct.refine = 0;
  const auto a = zoomed_pattern<64, 48>(1.0);
  const auto b = zoomed_pattern<64, 48>(1.03);
  const double c = reference_c(a, b);
  const DistanceMeasure m = measure_ttc(a, b, 1.0f, direct);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.value, 1.0 / c - 0.5, 1e-4 / c);
}

TEST(MeasureTtc, ContractionAndStillnessAreInvalid) {
  const auto a = zoomed_pattern<32, 24>(1.05);
  const auto b = zoomed_pattern<32, 24>(1.0);
  EXPECT_FALSE(measure_ttc(a, b, 0.25f).valid);  // moving away
  EXPECT_FALSE(measure_ttc(a, a, 0.25f).valid);  // not moving: tau infinite
}

TEST(MeasureTtc, InvalidOnFramesWithoutInformation) {
  const auto tex = zoomed_pattern<32, 24>(1.0);
  const auto tex2 = zoomed_pattern<32, 24>(1.05);
  const auto black = testing::uniform_frame<32, 24>(0);
  const auto white = testing::uniform_frame<32, 24>(255);
  const auto grey = testing::noisy_uniform<32, 24>(128, 2.5, 7);
  const auto grey2 = testing::noisy_uniform<32, 24>(128, 2.5, 8);
  EXPECT_FALSE(measure_ttc(black, black, 0.25f).valid);
  EXPECT_FALSE(measure_ttc(white, white, 0.25f).valid);
  EXPECT_FALSE(measure_ttc(grey, grey2, 0.25f).valid);
  EXPECT_FALSE(measure_ttc(tex, black, 0.25f).valid);
  EXPECT_FALSE(measure_ttc(white, tex2, 0.25f).valid);
  EXPECT_TRUE(measure_ttc(tex, tex2, 0.25f).valid);
}

TEST(MeasureTtc, BadTimeStepIsInvalid) {
  const auto a = zoomed_pattern<32, 24>(1.0);
  const auto b = zoomed_pattern<32, 24>(1.05);
  EXPECT_FALSE(measure_ttc(a, b, 0.0f).valid);
  EXPECT_FALSE(measure_ttc(a, b, -0.25f).valid);
  EXPECT_FALSE(measure_ttc(a, b, std::numeric_limits<float>::quiet_NaN()).valid);
  EXPECT_FALSE(measure_ttc(a, b, std::numeric_limits<float>::infinity()).valid);
}

TEST(MeasureTtc, DistanceIsSpeedTimesTau) {
  DistanceMeasure tau{12.5f, true};
  const DistanceMeasure d = ttc_distance_m(tau, 0.4f);
  EXPECT_TRUE(d.valid);
  EXPECT_FLOAT_EQ(d.value, 5.0f);
  EXPECT_FALSE(ttc_distance_m(tau, 0.0f).valid);  // standing still: no distance from tau
  EXPECT_FALSE(ttc_distance_m(DistanceMeasure{}, 0.4f).valid);
}

}  // namespace
}  // namespace lrnav
