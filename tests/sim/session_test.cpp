// SPDX-License-Identifier: MIT
// SimSession: the firmware's closed-loop harness refuses what it cannot run.
#include <gtest/gtest.h>

#include <chrono>

#include "firmware/sim_session.h"

namespace lrnav::fw {
namespace {

class HostClock final : public hal::Clock {
 public:
  int64_t now_us() const override {
    return std::chrono::duration_cast<std::chrono::microseconds>(
               std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void sleep_until_us(int64_t) override {}
};

TEST(SimSession, InvalidControllerConfigIsReported) {
  std::unique_ptr<PerceptionStage> perception;
  ASSERT_TRUE(make_core_perception(perception).ok());
  HostClock host;
  hal::NullLog log;
  SimSessionOptions opt;
  opt.controller.frame_rate_hz = -1.0f;
  SimSession s(sim::default_world(), opt, host, log);
  EXPECT_EQ(s.start(std::move(perception)).code, Errc::invalid_argument);
  s.step();  // harmless when not running
  EXPECT_EQ(s.summary().distance_m, 0.0);
}

TEST(SimSession, NeedsAPerceptionStage) {
  HostClock host;
  hal::NullLog log;
  SimSession s(sim::default_world(), SimSessionOptions{}, host, log);
  EXPECT_EQ(s.start(nullptr).code, Errc::invalid_argument);
}

TEST(SimSession, RunsAndScoresTheTruePath) {
  std::unique_ptr<PerceptionStage> perception;
  ASSERT_TRUE(make_core_perception(perception).ok());
  HostClock host;
  hal::NullLog log;
  SimSession s(sim::default_world(), SimSessionOptions{}, host, log);
  ASSERT_TRUE(s.start(std::move(perception)).ok());
  while (s.sim_seconds() < 10.0) s.step();
  const SimSummary m = s.summary();
  EXPECT_NEAR(m.sim_s, 10.0, 0.05);
  EXPECT_GE(m.frames, 290u) << "30 frames per simulated second";
  EXPECT_EQ(m.corridors, 7);
  EXPECT_GT(m.coverage, 0.0);
  EXPECT_NEAR(m.distance_m, s.scorer().distance_m(), 1e-12);
  EXPECT_GT(s.controller().scheduler().tick_stats().ticks, 290u);
}

}  // namespace
}  // namespace lrnav::fw
