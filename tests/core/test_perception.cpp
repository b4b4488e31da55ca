// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/perception.h"
#include "heading_test_frames.h"

namespace lrnav {
namespace {

void expect_finite(const PerceptionOutput& o) {
  EXPECT_TRUE(std::isfinite(o.heading_deg));
  EXPECT_TRUE(std::isfinite(o.heading_raw_deg));
  EXPECT_TRUE(std::isfinite(o.distance_m));
  EXPECT_TRUE(std::isfinite(o.entropy));
  EXPECT_TRUE(std::isfinite(o.heading_sigma_deg));
  for (const ColumnEstimate& c : o.col) EXPECT_TRUE(std::isfinite(c.col) && std::isfinite(c.confidence));
  for (float d : o.dist_m) EXPECT_TRUE(std::isfinite(d));
  for (float h : o.col_heading_deg) EXPECT_TRUE(std::isfinite(h));
}

TEST(Perception, InitRejectsBadConfigurationAndCalibration) {
  static Perception<32, 24> p;
  PerceptionConfig cfg;
  Calibration cal = default_calibration();
  EXPECT_TRUE(p.init(cfg, cal).ok());
  cfg.hfov_deg = 5.0f;
  EXPECT_FALSE(p.init(cfg, cal).ok());
  cfg = {};
  cfg.gate_fraction = 1.5f;
  EXPECT_FALSE(p.init(cfg, cal).ok());
  cfg = {};
  cfg.horizon_row = NAN;
  EXPECT_FALSE(p.init(cfg, cal).ok());
  cfg = {};
  cal[MeasureId::col_phase].variance = 0.0f;
  EXPECT_FALSE(p.init(cfg, cal).ok());
  cal = default_calibration();
  cal[MeasureId::dist_ttc].gain = NAN;
  EXPECT_FALSE(p.init(cfg, cal).ok());
  // Not initialised: process() returns an invalid output and does nothing else.
  const PerceptionOutput& o = p.process(test::uniform_frame<32, 24>(100), 0, 0.4f);
  EXPECT_FALSE(o.valid);
}

TEST(Perception, FanFrameGivesThePinholeHeadingOfItsCentre) {
  static Perception<32, 24> p;
  PerceptionConfig cfg;
  cfg.gate_enabled = false;
  ASSERT_TRUE(p.init(cfg, default_calibration()).ok());
  std::mt19937 rng(1);
  const float xv = 11.0f;  // left of the centre: the robot is turned right, heading > 0
  const PerceptionOutput& o = p.process(test::fan_frame<32, 24>(xv, 11.5, &rng, 2.0), 0, 0.0f);
  ASSERT_TRUE(o.valid);
  ASSERT_TRUE(o.col[index_of(MeasureId::col_phase)].valid);
  EXPECT_NEAR(o.col[index_of(MeasureId::col_phase)].col, xv, 0.3f);
  ASSERT_TRUE(o.heading_raw_valid);
  EXPECT_GT(o.heading_raw_deg, 0.0f);
  EXPECT_NEAR(o.heading_raw_deg, pinhole_heading_deg(xv, 56.0f), 1.5f);
  expect_finite(o);
}

TEST(Perception, BlankFramesAreInvalidAndLeaveTheFilterUntouched) {
  static Perception<32, 24> p;
  PerceptionConfig cfg;
  cfg.gate_enabled = false;
  ASSERT_TRUE(p.init(cfg, default_calibration()).ok());
  std::mt19937 rng(2);
  for (int k = 0; k < 4; ++k) p.process(test::fan_frame<32, 24>(12.0, 11.5, &rng, 2.0), 250000 * k, 0.4f);
  const float h = p.output().heading_deg, d = p.output().distance_m, s = p.output().heading_sigma_deg;
  for (int v : {0, 255, 128}) {
    const PerceptionOutput& o = p.process(test::uniform_frame<32, 24>(static_cast<uint8_t>(v)), 1000000 + v, 0.4f);
    EXPECT_FALSE(o.valid);
    EXPECT_FALSE(o.heading_raw_valid);
    for (const ColumnEstimate& c : o.col) EXPECT_FALSE(c.valid);
    for (bool dv : o.dist_valid) EXPECT_FALSE(dv);
    EXPECT_EQ(o.heading_deg, h);
    EXPECT_EQ(o.distance_m, d);
    EXPECT_EQ(o.heading_sigma_deg, s);
  }
}

template <int W, int H>
void random_frames_never_give_nan() {
  static Perception<W, H> p;
  ASSERT_TRUE(p.init(PerceptionConfig{}, default_calibration()).ok());
  std::mt19937 rng(W);
  int64_t t = 0;
  for (int k = 0; k < 200; ++k) {
    Frame<W, H> f;
    switch (k % 4) {
      case 0: f = test::random_frame<W, H>(rng); break;
      case 1: f = test::uniform_frame<W, H>(static_cast<uint8_t>(rng() % 256)); break;
      case 2: f = test::fan_frame<W, H>(static_cast<double>(rng() % W), (H - 1) / 2.0, &rng, 5.0); break;
      default: f = test::random_frame<W, H>(rng, 100, 140); break;
    }
    // Time jumps backwards, stands still and leaps forward; speed goes negative and NaN.
    t += static_cast<int64_t>(rng() % 3) == 0 ? -100000 : static_cast<int64_t>(rng() % 2000000);
    const float speed = k % 17 == 0 ? NAN : (k % 5 == 0 ? -1.0f : 0.4f);
    expect_finite(p.process(f, t, speed));
  }
}

TEST(Perception, RandomAndMalformedInputNeverGivesNanOrInf) {
  random_frames_never_give_nan<64, 48>();
  random_frames_never_give_nan<32, 24>();
  random_frames_never_give_nan<16, 12>();
  random_frames_never_give_nan<8, 6>();
}

TEST(Perception, GateSkipsAnUnchangedFrameUntilReset) {
  static Perception<32, 24> p;
  ASSERT_TRUE(p.init(PerceptionConfig{}, default_calibration()).ok());
  std::mt19937 rng(3);
  const Frame32 f = test::fan_frame<32, 24>(15.0, 11.5, &rng, 2.0);
  EXPECT_FALSE(p.process(f, 0, 0.4f).gated);
  const PerceptionOutput& o = p.process(f, 250000, 0.4f);
  EXPECT_TRUE(o.gated);
  EXPECT_TRUE(o.valid);
  EXPECT_FALSE(o.heading_raw_valid) << "a gated frame computes no measures";
  p.reset();
  EXPECT_FALSE(p.process(f, 500000, 0.4f).gated) << "reset: the next frame is processed";
  PerceptionConfig nogate;
  nogate.gate_enabled = false;
  ASSERT_TRUE(p.init(nogate, default_calibration()).ok());
  p.process(f, 0, 0.4f);
  EXPECT_FALSE(p.process(f, 250000, 0.4f).gated);
}

TEST(FuseHeadings, WeightedMedianThenMeanOfTheAgreeingMeasures) {
  std::array<float, kHeadingMeasures> h{1.0f, 1.5f, 30.0f, 2.0f, -25.0f};
  std::array<bool, kHeadingMeasures> v{true, true, true, true, true};
  std::array<float, kHeadingMeasures> w{1, 1, 1, 1, 1}, sd{1, 1, 1, 1, 1};
  std::array<bool, kHeadingMeasures> used{};
  float fused = 0;
  ASSERT_TRUE(fuse_headings(h, v, w, sd, 2.5f, 4.0f, fused, used));
  EXPECT_NEAR(fused, 1.5f, 1e-5f);  // mean of 1, 1.5, 2; 30 and -25 rejected
  EXPECT_TRUE(used[0] && used[1] && used[3]);
  EXPECT_FALSE(used[2] || used[4]);
  // A dominant weight moves the median onto its measure.
  w = {1, 1, 10, 1, 1};
  ASSERT_TRUE(fuse_headings(h, v, w, sd, 2.5f, 4.0f, fused, used));
  EXPECT_NEAR(fused, 30.0f, 1e-5f);
  // Nothing valid: no estimate.
  v.fill(false);
  EXPECT_FALSE(fuse_headings(h, v, w, sd, 2.5f, 4.0f, fused, used));
  // NaN inputs are ignored.
  v.fill(true);
  h = {NAN, 3.0f, NAN, NAN, NAN};
  w.fill(1.0f);
  ASSERT_TRUE(fuse_headings(h, v, w, sd, 2.5f, 4.0f, fused, used));
  EXPECT_EQ(fused, 3.0f);
}

}  // namespace
}  // namespace lrnav
