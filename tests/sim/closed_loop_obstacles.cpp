// SPDX-License-Identifier: MIT
// Closed loop with obstacles (issue #10 targets): per obstacle world, 30 simulated minutes
// without touching a box or a person; and the obstacle-free worlds of issue #4 without a
// single protective stop (no false stops). Registered enabled (LRNAV_SIM_OBSTACLE_LOOP=OFF
// disables them all, for slow trees); the cases that do not meet their target yet are
// instantiated DISABLED_ with the reason; the figures are in docs/safety.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "drivers/sim/world_toml.h"
#include "firmware/sim_session.h"

namespace lrnav::fw {
namespace {

struct Case {
  const char* world;  // under worlds/, "" = built in
  double minutes;
};

void PrintTo(const Case& c, std::ostream* os) { *os << (c.world[0] ? c.world : "built-in") << " " << c.minutes << " min"; }

// TRUE free distance of the footprint pushed straight along its heading (dir +1) or backwards
// (-1) before it touches a wall, a box or a person; max_m when nothing within.
double true_free(const SimSession& s, double dir, double max_m) {
  sim::Footprint f = s.base().footprint();
  const double yaw = f.yaw_deg * 3.14159265358979323846 / 180.0;
  const double x0 = f.x_m, z0 = f.z_m;
  for (double d = 0.0; d <= max_m; d += 0.02) {
    f.x_m = x0 + dir * d * std::sin(yaw);
    f.z_m = z0 + dir * d * std::cos(yaw);
    if (s.map().collides(f) || s.obstacles().clearance(f) <= 0.0) return d;
  }
  return max_m;
}

struct RunResult {
  SimSummary m;
  uint32_t false_stops = 0;  // stops with nothing within stop distance + 0.10 m where it was going
};

RunResult run(const Case& c) {
  sim::World world = sim::default_world();
  if (c.world[0] != '\0') {
    std::string err;
    EXPECT_TRUE(sim::load_world_file(std::string(LRNAV_SOURCE_DIR) + "/worlds/" + c.world, world, err).ok()) << err;
  }
  std::unique_ptr<PerceptionStage> perception;
  EXPECT_TRUE(make_core_perception(perception).ok());
  hal::ManualClock cpu;  // no task is skipped for lack of time: the run is reproducible
  hal::NullLog log;
  SimSessionOptions opt;
  opt.seed = 1;
  SimSession s(world, opt, cpu, log);
  EXPECT_TRUE(s.start(std::move(perception)).ok());
  RunResult r;
  uint32_t stops = 0;
  while (s.sim_seconds() < c.minutes * 60.0) {
    s.step();
    const uint32_t now = s.controller().safety().protective_stops();
    if (now == stops) continue;
    stops = now;
    const explore::Command& want = s.controller().telemetry().explorer_cmd;
    const double limit = s.controller().config().safety.stop_distance_m + 0.10;
    bool is_false = false;
    const double tf = std::fabs(want.v_mps) >= 0.01f ? true_free(s, want.v_mps > 0 ? 1.0 : -1.0, 2.0) : -1.0;
    if (std::fabs(want.v_mps) >= 0.01f) {
      is_false = tf >= limit;
    } else {  // rotation stopped with 0.15 m all round
      is_false = s.map().clearance(s.base().footprint()) > 0.15 && s.obstacles().clearance(s.base().footprint()) > 0.15;
    }
    if (is_false) ++r.false_stops;
    const SafetyOutput& so = s.controller().telemetry().safety;
    std::printf("  stop at t=%.1f s: want v %.2f w %.2f, layer free %.2f m (sonar %d, %s), true straight free %.2f m, "
                "wall clearance %.2f m%s\n",
                s.sim_seconds(), static_cast<double>(want.v_mps), static_cast<double>(want.w_radps),
                static_cast<double>(so.free_m), so.sonar, safety_reason_name(so.reason), tf,
                s.map().clearance(s.base().footprint()), is_false ? " FALSE" : "");
  }
  s.stop();
  r.m = s.summary();
  const SimSummary& m = r.m;
  std::printf("%s: %.1f min, %.1f m, coverage %.3f, wall collisions %u (min clearance %.3f m), obstacle collisions %u, "
              "min obstacle clearance %.3f m, protective stops %u (false %u), interventions %u, blocked %u\n",
              c.world[0] ? c.world : "built-in", m.sim_s / 60.0, m.distance_m, m.coverage, m.collisions,
              m.min_clearance_m, m.obstacle_collisions, m.min_obstacle_clearance_m, m.protective_stops, r.false_stops,
              m.safety_interventions, m.blocked);
  return r;
}

std::string name_of(const ::testing::TestParamInfo<Case>& i) {
  std::string n = i.param.world[0] ? i.param.world : "builtin";
  return n.substr(0, n.find('.'));
}

class ObstacleLoop : public ::testing::TestWithParam<Case> {};

TEST_P(ObstacleLoop, NoContactWithABoxOrAPerson) {
  const RunResult r = run(GetParam());
  const SimSummary& m = r.m;
  RecordProperty("false_stops", std::to_string(r.false_stops));
  RecordProperty("min_obstacle_clearance_m", std::to_string(m.min_obstacle_clearance_m));
  RecordProperty("protective_stops", std::to_string(m.protective_stops));
  RecordProperty("distance_m", std::to_string(m.distance_m));
  EXPECT_EQ(m.obstacle_collisions, 0u);
  EXPECT_EQ(m.collisions, 0u);
  EXPECT_GT(m.distance_m, 20.0) << "the robot must actually explore";
}

INSTANTIATE_TEST_SUITE_P(Worlds, ObstacleLoop,
                         ::testing::Values(Case{"boxes_corridor.toml", 30.0}, Case{"door_crossing.toml", 30.0},
                                           Case{"oncoming_person.toml", 30.0}),
                         name_of);

class FalseStops : public ::testing::TestWithParam<Case> {};

TEST_P(FalseStops, NoProtectiveStopWithoutObstacles) {
  const RunResult r = run(GetParam());
  const SimSummary& m = r.m;
  RecordProperty("protective_stops", std::to_string(m.protective_stops));
  RecordProperty("false_stops", std::to_string(r.false_stops));
  RecordProperty("safety_interventions", std::to_string(m.safety_interventions));
  RecordProperty("coverage", std::to_string(m.coverage));
  EXPECT_EQ(r.false_stops, 0u) << "stops with the path clear";
  EXPECT_EQ(m.protective_stops, 0u) << "issue #10: no protective stop at all in the obstacle-free worlds";
}

INSTANTIATE_TEST_SUITE_P(Worlds, FalseStops,
                         ::testing::Values(Case{"wide_plus.toml", 30.0}, Case{"comb.toml", 5.0},
                                           Case{"narrow_loop.toml", 5.0}, Case{"grid.toml", 5.0},
                                           Case{"small_t.toml", 3.0}, Case{"", 5.0}, Case{"facing_wall.toml", 4.0}),
                         name_of);
// The 30-minute runs of the other free worlds assert no protective stop too, in the plain
// tree (tests/sim/closed_loop.cpp); wide_plus, whose 30-minute coverage case is not met yet,
// is checked here over its whole 30 minutes.

// The vision cue against the truth, frame by frame: "an obstacle ahead" when the footprint,
// pushed straight ahead, touches a box or a person within 0.2..2.0 m (what the lower image
// region sees); "clear" when it touches nothing, wall or obstacle, within 3 m; frames with
// only a wall within 3 m (a corridor's end: not floor either) are counted apart and printed.
// Detection rate = detected / ahead; false detections = detected / clear.
// with_walls: a wall counts too (the end wall of a corridor is not floor either).
double true_free_ahead(const SimSession& s, double max_m, bool with_walls) {
  sim::Footprint f = s.base().footprint();
  const double yaw = f.yaw_deg * 3.14159265358979323846 / 180.0;
  const double x0 = f.x_m, z0 = f.z_m;
  for (double d = 0.0; d <= max_m; d += 0.05) {
    f.x_m = x0 + d * std::sin(yaw);
    f.z_m = z0 + d * std::cos(yaw);
    if (s.obstacles().clearance(f) <= 0.0) return d;
    if (with_walls && s.map().clearance(f) <= 0.0) return d;
  }
  return 1e9;
}

class VisionCue : public ::testing::TestWithParam<Case> {};

TEST_P(VisionCue, DetectionAndFalseDetectionRates) {
  const Case& c = GetParam();
  sim::World world;
  std::string err;
  ASSERT_TRUE(sim::load_world_file(std::string(LRNAV_SOURCE_DIR) + "/worlds/" + c.world, world, err).ok()) << err;
  std::unique_ptr<PerceptionStage> perception;
  ASSERT_TRUE(make_core_perception(perception).ok());
  hal::ManualClock cpu;
  hal::NullLog log;
  SimSession s(world, SimSessionOptions{}, cpu, log);
  ASSERT_TRUE(s.start(std::move(perception)).ok());
  int ahead = 0, hit = 0, clear = 0, false_hit = 0, wall = 0, wall_hit = 0;
  while (s.sim_seconds() < c.minutes * 60.0) {
    s.step();
    const Telemetry& t = s.controller().telemetry();
    if (!t.new_frame || !t.cue.valid) continue;
    const double d = true_free_ahead(s, 3.0, false);
    const double dw = true_free_ahead(s, 3.0, true);
    if (d >= 0.2 && d <= 2.0) {
      ++ahead;
      hit += t.cue.detected ? 1 : 0;
    } else if (dw > 3.0) {
      ++clear;
      false_hit += t.cue.detected ? 1 : 0;
    } else if (d > 3.0) {
      ++wall;
      wall_hit += t.cue.detected ? 1 : 0;
    }
  }

  s.stop();
  const double rate = ahead ? static_cast<double>(hit) / ahead : 0.0;
  const double false_rate = clear ? static_cast<double>(false_hit) / clear : 0.0;
  std::printf("%s: vision cue detected %d of %d frames with an obstacle ahead (%.3f), %d false of %d clear (%.4f), "
              "%d of %d with only a wall within 3 m\n",
              c.world, hit, ahead, rate, false_hit, clear, false_rate, wall_hit, wall);
  RecordProperty("detection_rate", std::to_string(rate));
  RecordProperty("false_detection_rate", std::to_string(false_rate));
  RecordProperty("frames_with_obstacle_ahead", std::to_string(ahead));
  RecordProperty("wall_ahead_detection_rate", std::to_string(wall ? static_cast<double>(wall_hit) / wall : 0.0));
  EXPECT_LE(false_rate, 0.05);
  // Where the robot meets obstacles, the cue sees a good part of them (the sonars see the
  // rest; low boxes closer than ~1 m are below its region): 40-76 % measured, bound 30 %.
  if (ahead >= 100) {
    EXPECT_GE(rate, 0.30);
  }
}

INSTANTIATE_TEST_SUITE_P(Worlds, VisionCue,
                         ::testing::Values(Case{"door_crossing.toml", 10.0}, Case{"boxes_corridor.toml", 10.0},
                                           Case{"oncoming_person.toml", 10.0}),
                         name_of);

}  // namespace
}  // namespace lrnav::fw
