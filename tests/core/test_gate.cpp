// SPDX-License-Identifier: MIT
// Rapid-perception gate (section 8.4).
#include <gtest/gtest.h>

#include <limits>

#include "core/frame_entropy.h"
#include "core/gate.h"
#include "tests/core/distance_test_frames.h"

namespace lrnav {
namespace {

TEST(Gate, FirstFrameIsProcessedAndSetsTheScale) {
  Gate g;
  EXPECT_FALSE(g.has_reference());
  EXPECT_EQ(g.decide(4.0f), GateDecision::process);
  EXPECT_TRUE(g.has_reference());
  EXPECT_FLOAT_EQ(g.first_entropy(), 4.0f);
  EXPECT_FLOAT_EQ(g.reference_entropy(), 4.0f);
}

TEST(Gate, SkipsBelowThresholdOfFirstFrameEntropy) {
  Gate g;  // threshold 0.01 of 4 bits = 0.04 bits
  g.decide(4.0f);
  EXPECT_EQ(g.decide(4.039f), GateDecision::skip);
  EXPECT_EQ(g.decide(3.961f), GateDecision::skip);
  EXPECT_EQ(g.decide(4.041f), GateDecision::process);
  EXPECT_EQ(g.processed(), 2u);
  EXPECT_EQ(g.skipped(), 2u);
}

TEST(Gate, ReferenceIsTheLastProcessedFrameNotTheLastFrame) {
  Gate g;
  g.decide(4.0f);
  // A slow drift of 0.015 bits per frame: skipped until it adds up to 0.04 against the
  // last processed frame.
  EXPECT_EQ(g.decide(4.015f), GateDecision::skip);
  EXPECT_EQ(g.decide(4.030f), GateDecision::skip);
  EXPECT_EQ(g.decide(4.045f), GateDecision::process);
  EXPECT_FLOAT_EQ(g.reference_entropy(), 4.045f);
  EXPECT_FLOAT_EQ(g.first_entropy(), 4.0f);  // the scale stays the corridor's first frame
  EXPECT_EQ(g.decide(4.06f), GateDecision::skip);
}

TEST(Gate, ResetStartsANewCorridor) {
  Gate g;
  g.decide(4.0f);
  EXPECT_EQ(g.decide(4.0f), GateDecision::skip);
  g.reset();
  EXPECT_FALSE(g.has_reference());
  EXPECT_EQ(g.decide(4.0f), GateDecision::process);  // same entropy, but a new corridor
  EXPECT_EQ(g.decide(2.0f), GateDecision::process);
  EXPECT_FLOAT_EQ(g.first_entropy(), 4.0f);
  // after a turn into a low-entropy corridor the scale is the new first frame
  g.reset();
  g.decide(1.0f);
  EXPECT_EQ(g.decide(1.011f), GateDecision::process);  // 0.011 > 0.01 * 1 bit
}

TEST(Gate, DisabledProcessesEveryFrame) {
  GateParams p;
  p.enabled = false;
  Gate g(p);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(g.decide(3.0f), GateDecision::process);
}

TEST(Gate, MaxSkipsForcesProcessing) {
  GateParams p;
  p.max_skips = 3;
  Gate g(p);
  g.decide(3.0f);
  EXPECT_EQ(g.decide(3.0f), GateDecision::skip);
  EXPECT_EQ(g.decide(3.0f), GateDecision::skip);
  EXPECT_EQ(g.decide(3.0f), GateDecision::skip);
  EXPECT_EQ(g.decide(3.0f), GateDecision::process);
  EXPECT_EQ(g.decide(3.0f), GateDecision::skip);
}

TEST(Gate, ThresholdIsConfigurable) {
  GateParams p;
  p.threshold = 0.1f;
  Gate g(p);
  g.decide(2.0f);
  EXPECT_EQ(g.decide(2.19f), GateDecision::skip);
  EXPECT_EQ(g.decide(2.21f), GateDecision::process);
  EXPECT_NEAR(g.last_change(), 0.105f, 1e-5f);
}

TEST(Gate, NonFiniteEntropyIsProcessedButNeverAReference) {
  Gate g;
  EXPECT_EQ(g.decide(std::numeric_limits<float>::quiet_NaN()), GateDecision::process);
  EXPECT_FALSE(g.has_reference());
  g.decide(4.0f);
  EXPECT_EQ(g.decide(std::numeric_limits<float>::infinity()), GateDecision::process);
  EXPECT_FLOAT_EQ(g.reference_entropy(), 4.0f);
  EXPECT_EQ(g.decide(4.0f), GateDecision::skip);
}

TEST(Gate, BlackFirstFrameDoesNotFreezeTheGate) {
  Gate g;
  g.decide(0.0f);  // lens covered at start: no scale yet
  EXPECT_EQ(g.decide(0.0f), GateDecision::process);
  EXPECT_EQ(g.decide(3.0f), GateDecision::process);
  EXPECT_FLOAT_EQ(g.first_entropy(), 3.0f);
  EXPECT_EQ(g.decide(3.0f), GateDecision::skip);
}

TEST(Gate, DecidesOnFramesWithTheirEntropy) {
  Gate g;
  const auto a = testing::zoomed_pattern<32, 24>(1.0);
  const auto b = testing::random_frame<32, 24>(4);
  float h = -1.0f;
  EXPECT_EQ(g.decide(a, &h), GateDecision::process);
  EXPECT_FLOAT_EQ(h, frame_entropy_bits(a));
  EXPECT_EQ(g.decide(a), GateDecision::skip);
  EXPECT_EQ(g.decide(b), GateDecision::process);
  const auto c = testing::zoomed_pattern<64, 48>(1.0);
  Gate g64;
  EXPECT_EQ(g64.decide(c), GateDecision::process);
  EXPECT_EQ(g64.decide(c), GateDecision::skip);
}

}  // namespace
}  // namespace lrnav
