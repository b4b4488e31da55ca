// SPDX-License-Identifier: MIT
// The controller with fake HAL devices on a manual clock: the task table, the motion
// watchdog's stop times for each fault (bound: 200 ms), recovery when the fault clears,
// telemetry, and no heap use on the tick path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "firmware/controller.h"
#include "tests/explore/alloc_counter.h"
#include "tests/support/fake_hal.h"

namespace {

using namespace lrnav;

using fakes::FakeBase;
using fakes::FakeCamera;

class ScriptedPerception final : public fw::PerceptionStage {
 public:
  fw::PerceptionSample process(const NavFrame&, int64_t, float) override { ++calls; return sample; }
  void reset() override { ++resets; }
  const char* name() const override { return "scripted"; }
  fw::PerceptionSample sample{};
  int calls = 0, resets = 0;
};

fw::PerceptionSample corridor(float dist) {
  fw::PerceptionSample s;
  s.valid = s.heading_valid = s.distance_valid = true;
  s.distance_m = dist;
  s.entropy = 5.0f;
  return s;
}

struct Rig {
  hal::ManualClock clock;
  FakeCamera cam{clock};
  FakeBase base;
  ScriptedPerception perc;
  hal::NullLog log;
  fw::Controller ctl{cam, base, clock, log, perc};
  fw::ControllerConfig cfg;

  Rig() {
    cfg.explorer.side_probe_interval_m = 0.0f;  // the scripted world is one long corridor
    clock.set_us(10'000'000);
    perc.sample = corridor(20.0f);
  }
  void start() {
    ASSERT_TRUE(ctl.init(cfg).ok());
    ASSERT_TRUE(ctl.start().ok());
  }
  void tick() {
    ctl.tick();
    const int64_t next = ctl.next_tick_us();
    clock.sleep_until_us(next > clock.now_us() ? next : clock.now_us() + 1000);
  }
  void run(double s) {
    const int64_t end = clock.now_us() + static_cast<int64_t>(s * 1e6);
    while (clock.now_us() < end) tick();
  }
  // Runs until the base was last commanded zero forward speed (and zero turn if both);
  // returns the elapsed control time in ms, or -1 after 2 s.
  double ms_to_stop(bool both = true) {
    const int64_t t0 = clock.now_us();
    while (clock.now_us() - t0 < 2'000'000) {
      tick();
      if (base.v_ == 0.0f && (!both || base.w_ == 0.0f)) {
        const double ms = static_cast<double>(clock.now_us() - t0) / 1000.0;
        ::testing::Test::RecordProperty("stop_ms", std::to_string(ms));
        std::printf("  fault to zero command: %.1f ms\n", ms);
        return ms;
      }
    }
    return -1.0;
  }
  void drive() {
    start();
    run(3.0);  // startup -> follow, speed up
    ASSERT_EQ(ctl.telemetry().state, explore::State::follow);
    ASSERT_GT(base.v_, 0.2f);
  }
};

TEST(Controller, RejectsABadConfigurationByName) {
  Rig r;
  r.cfg.camera_budget_us = 0;
  const char* why = nullptr;
  EXPECT_FALSE(fw::validate(r.cfg, &why).ok());
  EXPECT_STREQ(why, "camera_budget_us must be 1..tick_budget_us");
  EXPECT_EQ(r.ctl.init(r.cfg).code, Errc::invalid_argument);
  EXPECT_EQ(r.ctl.start().code, Errc::bad_state);
  r.cfg = {};
  r.cfg.explorer.stop_distance_m = -1.0f;
  EXPECT_FALSE(fw::validate(r.cfg, &why).ok());
  EXPECT_STREQ(why, "stop_distance_m must be 0.3..10");
}

TEST(Controller, RunsTheTaskTableAndDrives) {
  Rig r;
  r.drive();
  const sched::Scheduler& s = r.ctl.scheduler();
  ASSERT_EQ(s.size(), 5);
  for (const char* name : {"camera", "explorer", "watchdog", "base", "stats"}) EXPECT_GE(s.find(name), 0) << name;
  const auto& cam = s.stats(s.find("camera"));
  EXPECT_NEAR(static_cast<double>(cam.count), 90.0, 3.0);  // 30 Hz for 3 s
  EXPECT_EQ(s.stats(s.find("watchdog")).skips, 0u);
  EXPECT_TRUE(r.base.motors);
  EXPECT_TRUE(r.ctl.telemetry().motion_allowed);
  EXPECT_GT(r.ctl.telemetry().frames, 80u);
  EXPECT_EQ(r.perc.calls, static_cast<int>(r.ctl.telemetry().frames));
  r.ctl.stop();
  EXPECT_EQ(r.base.v_, 0.0f);
  EXPECT_FALSE(r.base.motors);
}

TEST(Controller, TransitionsReachTheTelemetry) {
  Rig r;
  r.start();
  bool seen = false;
  for (int i = 0; i < 30 && !seen; ++i) {
    r.tick();
    const auto& t = r.ctl.telemetry();
    for (int k = 0; k < t.n_transitions; ++k)
      if (t.transitions[static_cast<size_t>(k)].to == explore::State::follow) seen = true;
  }
  EXPECT_TRUE(seen);
}

TEST(Controller, NoMotionBeforePerception) {
  Rig r;
  r.perc.sample.valid = false;
  r.start();
  r.run(1.0);
  EXPECT_EQ(r.base.v_, 0.0f);
  EXPECT_FALSE(r.ctl.telemetry().translation_allowed);
}

TEST(Controller, CameraStallStopsWithin200msAndResumes) {
  Rig r;
  r.drive();
  r.cam.stall = true;
  const double ms = r.ms_to_stop();
  EXPECT_GE(ms, 0.0);
  EXPECT_LE(ms, 200.0);
  EXPECT_TRUE(r.ctl.telemetry().faults & fw::fault_camera_stall);
  EXPECT_FALSE(r.ctl.telemetry().motion_allowed);
  r.cam.stall = false;
  r.run(3.0);
  EXPECT_TRUE(r.ctl.telemetry().motion_allowed);
  EXPECT_GT(r.base.v_, 0.1f) << explore::state_name(r.ctl.telemetry().state) << " "
                             << explore::reason_name(r.ctl.telemetry().reason);
}

TEST(Controller, CameraReportingLostStopsAtOnce) {
  Rig r;
  r.drive();
  r.cam.st_.state = hal::CameraState::lost;
  const double ms = r.ms_to_stop();
  EXPECT_GE(ms, 0.0);
  EXPECT_LE(ms, 40.0);
}

TEST(Controller, BaseLinkLostStopsWithin200msAndResumes) {
  Rig r;
  r.drive();
  r.base.silent = true;  // no packets arrive
  double ms = r.ms_to_stop();
  EXPECT_GE(ms, 0.0);
  EXPECT_LE(ms, 200.0);
  EXPECT_TRUE(r.ctl.telemetry().faults & fw::fault_base_lost);
  r.base.silent = false;
  r.run(3.0);
  EXPECT_GT(r.base.v_, 0.1f);
  r.base.state = hal::BaseState::lost;
  ms = r.ms_to_stop();
  EXPECT_GE(ms, 0.0);
  EXPECT_LE(ms, 40.0);
}

TEST(Controller, InvalidPerceptionStopsTranslationWithin200ms) {
  Rig r;
  r.drive();
  r.perc.sample.valid = false;
  const double ms = r.ms_to_stop(false);
  EXPECT_GE(ms, 0.0);
  EXPECT_LE(ms, 200.0);
  EXPECT_TRUE(r.ctl.telemetry().faults & fw::fault_perception_invalid);
  EXPECT_FALSE(r.ctl.telemetry().faults & fw::fault_perception_stale);
  // Rotation stays possible (recovery scan), within the configured rate.
  r.run(4.0);
  EXPECT_EQ(r.base.v_, 0.0f);
  EXPECT_LE(std::fabs(r.base.w_), r.cfg.invalid_turn_dps * 0.0175f + 1e-4f);
  r.perc.sample = corridor(20.0f);
  r.run(1.0);
  EXPECT_TRUE(r.ctl.telemetry().translation_allowed);
}

TEST(Controller, BackingOffAWallIsAllowedWhilePerceptionIsInvalid) {
  // Pressed against a wall: no corridor in view and the bumper pressed. The explorer backs
  // off; the watchdog lets the reverse command through (limited), never a forward one.
  Rig r;
  r.drive();
  r.perc.sample.valid = false;
  r.base.bumpers = 1;
  float min_v = 0.0f, max_v_after = 0.0f;
  bool backed_off = false;
  const int64_t end = r.clock.now_us() + 3'000'000;
  const int64_t t_fault = r.clock.now_us() + 300'000;
  while (r.clock.now_us() < end) {
    r.tick();
    if (r.ctl.telemetry().state == explore::State::back_off) backed_off = true;
    if (r.clock.now_us() > t_fault) max_v_after = std::fmax(max_v_after, r.base.v_);
    min_v = std::fmin(min_v, r.base.v_);
    if (backed_off) r.base.bumpers = 0;
  }
  EXPECT_TRUE(backed_off);
  EXPECT_TRUE(r.ctl.telemetry().faults & fw::fault_perception_invalid);
  EXPECT_LT(min_v, -0.05f) << "the back-off reached the base";
  EXPECT_GE(min_v, -r.cfg.invalid_reverse_mps - 1e-6f);
  EXPECT_EQ(max_v_after, 0.0f) << "never forward without valid perception";
}

TEST(Controller, InvalidPerceptionForTooLongStopsEverything) {
  Rig r;
  r.cfg.invalid_rotate_max_s = 2.0f;
  r.drive();
  r.perc.sample.valid = false;
  r.run(2.5);
  EXPECT_FALSE(r.ctl.telemetry().motion_allowed);
  EXPECT_EQ(r.base.v_, 0.0f);
  EXPECT_EQ(r.base.w_, 0.0f);
}

TEST(Controller, PerceptionResetWhenANewCorridorBegins) {
  Rig r;
  r.drive();
  const int before = r.perc.resets;
  r.perc.sample = corridor(1.2f);  // end of the corridor: stop, probe, turn
  r.perc.sample.entropy = 3.0f;    // a wall 1.2 m ahead fills the frame (else: a false end)
  r.run(20.0);
  EXPECT_GT(r.perc.resets, before);
}

TEST(Controller, NoHeapOnTheTickPath) {
  Rig r;
  r.drive();
  test::count_allocations(true);
  r.run(10.0);
  r.perc.sample = corridor(1.2f);
  r.run(10.0);
  r.cam.stall = true;
  r.run(1.0);
  test::count_allocations(false);
  EXPECT_EQ(test::allocations(), 0);
}

TEST(Controller, ProductionPerceptionStageRunsWithoutHeap) {
  std::unique_ptr<fw::PerceptionStage> stage;
  ASSERT_TRUE(fw::make_core_perception(stage).ok());
  ASSERT_NE(stage, nullptr);
  EXPECT_STREQ(stage->name(), "core");
  NavFrame f{};
  for (size_t i = 0; i < f.px.size(); ++i) f.px[i] = static_cast<uint8_t>((i * 13) & 0xff);
  test::count_allocations(true);
  for (int i = 0; i < 100; ++i) (void)stage->process(f, 1000 + i * 33333, 0.3f);
  stage->reset();
  test::count_allocations(false);
  EXPECT_EQ(test::allocations(), 0);
}

}  // namespace
