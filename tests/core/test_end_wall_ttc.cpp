// SPDX-License-Identifier: MIT
// End-wall time-to-collision: known answer on an approach to a textured plane, a corridor-like
// scene where the whole-frame estimate is fooled by fast-moving walls and the end-wall window
// is not, baseline choice from the history, and invalid input.
#include <gtest/gtest.h>

#include <cmath>

#include "core/end_wall_ttc.h"
#include "tests/core/distance_test_frames.h"

namespace lrnav {
namespace {

using testing::zoomed_pattern;

constexpr float kSpeed = 0.4f;   // m/s
constexpr int64_t kDtUs = 250000;  // 4 frames per second

// A frame at distance z from a plane seen at magnification 10 / z.
Frame32 plane_at(double z) { return zoomed_pattern<32, 24>(10.0 / z); }

// A corridor-like frame at time t_s, distance z from the end: inside the end-wall rectangle
// that EndWallParams predicts (half-width 1.3 f 1.25 / z, 1.3 f 2.3 / z up, 1.3 f 0.45 / z
// down, f = 30.1 px) a pattern at magnification 10 / z; outside it "walls" that expand as a
// surface kept 2 m away does, 5% per frame at 0.4 m/s and 4 fps, much faster than the end.
Frame32 corridor_at(double z, double t_s) {
  Frame32 f;
  const Frame32 end = zoomed_pattern<32, 24>(10.0 / z);
  const Frame32 wall = zoomed_pattern<32, 24>(1.7 * std::exp(kSpeed * t_s / 2.0));
  const double k = 1.3 * 30.1 / z;
  const double half = std::fmax(3.0, k * 1.25), up = std::fmax(3.0, k * 2.3), down = std::fmax(1.5, k * 0.45);
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 32; ++i) {
      const bool in = std::fabs(i - 15.5) <= half + 1 && j >= 11.5 - up - 1 && j <= 11.5 + down + 1;
      f.at(i, j) = in ? end.at(i, j) : wall.at(i, j);
    }
  return f;
}

TEST(EndWallTtc, ApproachToAPlaneGivesItsDistance) {
  static EndWallTtc<32, 24> ew;  // 12 KB of history: not on the test's stack
  ew.reset();
  const EndWallParams p;
  const double z0 = 8.0;
  for (int k = 0; k < 10; ++k) ew.push(plane_at(z0 - kSpeed * 0.25 * k), k * kDtUs);
  const double z = z0 - kSpeed * 0.25 * 9;
  // the window is sized for the true distance; the plane fills the frame anyway
  const DistanceMeasure tau = ew.measure(static_cast<float>(z), 0.0f, kSpeed, 15.5f, p);
  ASSERT_TRUE(tau.valid);
  EXPECT_NEAR(ttc_distance_m(tau, kSpeed).value, z, 0.08 * z);
  // 5% expansion wanted: 0.05 * 7.1 m / 0.4 m/s = 0.89 s; the nearest stored frame is 1 s old
  EXPECT_NEAR(ew.last_baseline_s(), 1.0f, 1e-6f);
}

TEST(EndWallTtc, SeesTheEndWallWhereTheWholeFrameSeesTheWalls) {
  static EndWallTtc<32, 24> ew;
  ew.reset();
  const EndWallParams p;
  const double z0 = 10.0;
  for (int k = 0; k < 12; ++k) ew.push(corridor_at(z0 - kSpeed * 0.25 * k, 0.25 * k), k * kDtUs);
  const double z = z0 - kSpeed * 0.25 * 11;
  const DistanceMeasure end_wall = ew.measure(static_cast<float>(z), 0.0f, kSpeed, 15.5f, p);
  ASSERT_TRUE(end_wall.valid);
  EXPECT_NEAR(ttc_distance_m(end_wall, kSpeed).value, z, 0.15 * z);
  // the whole frame over the same baseline is dominated by the near walls
  const double b = ew.last_baseline_s();
  const Frame32 prev = corridor_at(z + kSpeed * b, 0.25 * 11 - b);
  const Frame32 cur = corridor_at(z, 0.25 * 11);
  const DistanceMeasure whole = measure_ttc(prev, cur, ew.last_baseline_s());
  ASSERT_TRUE(whole.valid);
  EXPECT_LT(ttc_distance_m(whole, kSpeed).value, 0.6 * z);
}

TEST(EndWallTtc, VanishingPointMovesTheWindow) {
  static EndWallTtc<32, 24> ew;
  ew.reset();
  EndWallParams p;
  for (int k = 0; k < 6; ++k) ew.push(plane_at(6.0 - 0.1 * k), k * kDtUs);
  (void)ew.measure(5.5f, 0.0f, kSpeed, 10.0f, p);
  const TtcParams& w = ew.last_window();
  EXPECT_NEAR(0.5f * (w.x_min + w.x_max), 10.0f, 1e-5f);
  EXPECT_FLOAT_EQ(w.foe_x, 10.0f);
  p.foe_at_vp = false;  // robot moving along its optical axis: FOE at the image centre
  (void)ew.measure(5.5f, 0.0f, kSpeed, 10.0f, p);
  EXPECT_TRUE(std::isnan(ew.last_window().foe_x));
  // at 64x48 the same 32-pixel column maps to 2 * (10 + 0.5) - 0.5 = 20.5
  static EndWallTtc<64, 48> ew64;
  for (int k = 0; k < 6; ++k) ew64.push(zoomed_pattern<64, 48>(10.0 / (6.0 - 0.1 * k)), k * kDtUs);
  (void)ew64.measure(5.5f, 0.0f, kSpeed, 10.0f, EndWallParams{});
  EXPECT_NEAR(0.5f * (ew64.last_window().x_min + ew64.last_window().x_max), 20.5f, 1e-5f);
}

TEST(EndWallTtc, InvalidWithoutHistoryMotionOrVanishingPoint) {
  static EndWallTtc<32, 24> ew;
  ew.reset();
  const EndWallParams p;
  EXPECT_FALSE(ew.measure(5.0f, 0.0f, kSpeed, 15.5f, p).valid);  // empty
  ew.push(plane_at(5.0), 0);
  EXPECT_FALSE(ew.measure(5.0f, 0.0f, kSpeed, 15.5f, p).valid);  // one frame
  ew.push(plane_at(4.9), kDtUs);
  EXPECT_TRUE(ew.measure(4.9f, 0.0f, kSpeed, 15.5f, p).valid);
  EXPECT_FALSE(ew.measure(4.9f, 0.0f, 0.0f, 15.5f, p).valid);                                        // standing
  EXPECT_FALSE(ew.measure(4.9f, 0.0f, kSpeed, std::numeric_limits<float>::quiet_NaN(), p).valid);  // no VP
  // no usable prediction: the window falls back to the nearest distance (the whole frame)
  const DistanceMeasure fallback = ew.measure(std::numeric_limits<float>::quiet_NaN(), -1.0f, kSpeed, 15.5f, p);
  EXPECT_TRUE(fallback.valid);
  EXPECT_TRUE(std::isfinite(fallback.value));
  ew.push(plane_at(4.8), 0);  // time went back: history restarts
  EXPECT_EQ(ew.size(), 1);
  EXPECT_FALSE(ew.measure(4.8f, 0.0f, kSpeed, 15.5f, p).valid);
}

TEST(EndWallTtc, BlackFramesAreInvalid) {
  static EndWallTtc<32, 24> ew;
  ew.reset();
  for (int k = 0; k < 4; ++k) ew.push(testing::uniform_frame<32, 24>(0), k * kDtUs);
  EXPECT_FALSE(ew.measure(5.0f, 0.0f, kSpeed, 15.5f, EndWallParams{}).valid);
}


// Baselines by travel: at 30 Hz the history keeps frames push_spacing_m apart, and the
// reading is the expansion over about expansion * d of travel whatever the frame rate.
TEST(EndWallTtc, TravelBaselineIsIndependentOfTheFrameRate) {
  static EndWallTtc<32, 24> ew;
  const EndWallParams p;
  for (const double rate : {4.0, 30.0}) {
    ew.reset();
    const double z0 = 8.0, v = 0.4;
    const int frames = static_cast<int>(rate * 2.5);
    double z = z0;
    for (int k = 0; k < frames; ++k) {
      z = z0 - v * k / rate;
      ew.push(plane_at(z), static_cast<int64_t>(k * 1e6 / rate), static_cast<float>(z0 - z), p);
    }
    const EndWallReading r = ew.measure_travel(static_cast<float>(z), 0.0f, 15.5f, p);
    ASSERT_TRUE(r.valid) << rate;
    EXPECT_NEAR(r.baseline_m, p.expansion * z, 0.1) << rate;  // closest stored frame
    EXPECT_NEAR(r.distance_m(), z, 0.15 * z) << rate;
    EXPECT_GT(r.sd_expansion, 0.0f);
    EXPECT_LE(ew.size(), static_cast<int>(1.0 / p.push_spacing_m) + 2);  // 1 m of travel, spaced
  }
}

TEST(EndWallTtc, TravelHistoryNeedsTravel) {
  static EndWallTtc<32, 24> ew;
  ew.reset();
  const EndWallParams p;
  // Standing: every frame replaces the newest, no baseline.
  for (int k = 0; k < 20; ++k) ew.push(plane_at(5.0), k * 33333, 0.0f, p);
  EXPECT_EQ(ew.size(), 2);
  EXPECT_FALSE(ew.measure_travel(5.0f, 0.0f, 15.5f, p).valid);
  ew.push(plane_at(4.9), 20 * 33333, 0.05f, p);  // travel went back: restart
  ew.push(plane_at(4.9), 21 * 33333, 0.01f, p);
  EXPECT_EQ(ew.size(), 1);
  EXPECT_FALSE(ew.measure_travel(4.9f, 0.0f, std::numeric_limits<float>::quiet_NaN(), p).valid);
}


// An end wall z metres ahead as the simulator renders it at 32x24: a uniform rectangle
// (1 m either side, 1.85 m above and 0.45 m below the camera, f = 30.1 px) on a darker
// surround, each pixel the area-weighted mix of the two (edges blurred over a pixel), plus
// a faint texture on the wall. Its only strong gradients are its edges.
Frame32 end_wall_at(double z) {
  Frame32 f;
  const double k = 30.1 / z;
  const double x0 = 15.5 - k * 1.0, x1 = 15.5 + k * 1.0, y0 = 11.5 - k * 1.85, y1 = 11.5 + k * 0.45;
  const Frame32 tex = zoomed_pattern<32, 24>(10.0 / z);
  auto overlap = [](double a0, double a1, double b0, double b1) { return std::fmax(0.0, std::fmin(a1, b1) - std::fmax(a0, b0)); };
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 32; ++i) {
      const double a = overlap(i - 0.5, i + 0.5, x0, x1) * overlap(j - 0.5, j + 0.5, y0, y1);
      const double wall = 150.0 + 0.1 * (tex.at(i, j) - 128.0);
      f.at(i, j) = static_cast<uint8_t>(std::lround(70.0 + a * (wall - 70.0)));
    }
  return f;
}

// Near the end (a predicted distance below refine_near_m) the fit takes up to refine_near
// Gauss-Newton steps, farther away refine; either way an end wall's reading is its distance.
// (On this clean synthetic wall two steps already converge; on the simulator's frames they
// left the near readings about 7 % far: docs/algorithms/distance.md, tests/explore/distance_drive.)
TEST(EndWallTtc, NearTheEndTheFitTakesMoreRefinementSteps) {
  static EndWallTtc<32, 24> ew;
  EndWallParams near_on;
  near_on.refine_near_m = 5.0f;
  EndWallParams near_off = near_on;
  near_off.refine_near_m = 0.0f;
  ASSERT_GT(near_on.refine_near, near_on.refine);
  for (const double z : {2.0, 3.0, 4.5, 7.0}) {
    ew.reset();
    const double b = std::fmax(0.1, 0.05 * z);  // about the baseline measure_travel picks
    ew.push(end_wall_at(z + b), 0, 0.0f, near_on);
    ew.push(end_wall_at(z), 300000, static_cast<float>(b), near_on);
    const EndWallReading on = ew.measure_travel(static_cast<float>(z), 0.0f, 15.5f, near_on);
    const int steps_on = ew.last_window().refine;
    const EndWallReading off = ew.measure_travel(static_cast<float>(z), 0.0f, 15.5f, near_off);
    const int steps_off = ew.last_window().refine;
    ASSERT_TRUE(on.valid && off.valid) << z;
    EXPECT_EQ(steps_on, z < 5.0 ? near_on.refine_near : near_on.refine) << z;
    EXPECT_EQ(steps_off, near_on.refine) << z;
    EXPECT_NEAR(on.distance_m(), z, 0.12 * z) << z;
    // More steps never move a converged fit away from the truth.
    const double e_true = on.baseline_m / z;
    EXPECT_LE(std::fabs(on.expansion - e_true), std::fabs(off.expansion - e_true) + 1e-4) << z;
  }
}

}  // namespace
}  // namespace lrnav
