// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "core/safety_layer.h"

namespace lrnav {
namespace {

// A ring like the Pioneer 3-AT's: 8 front transducers (90..-90 deg), 8 rear (-90..-270).
constexpr float kRing[16][3] = {
    {0.069f, 0.136f, 90},    {0.114f, 0.119f, 50},    {0.148f, 0.078f, 30},    {0.166f, 0.027f, 10},
    {0.166f, -0.027f, -10},  {0.148f, -0.078f, -30},  {0.114f, -0.119f, -50},  {0.069f, -0.136f, -90},
    {-0.157f, -0.136f, -90}, {-0.203f, -0.119f, -130}, {-0.237f, -0.078f, -150}, {-0.255f, -0.027f, -170},
    {-0.255f, 0.027f, 170},  {-0.237f, 0.078f, 150},  {-0.203f, 0.119f, 130},  {-0.157f, 0.136f, 90}};

SafetyInput clear_input(int64_t t_us, float v, float w, float range = 5.0f) {
  SafetyInput in;
  in.t_us = t_us;
  in.v_mps = v;
  in.w_radps = w;
  in.n_sonars = 16;
  for (int i = 0; i < 16; ++i) in.sonar[i] = {kRing[i][0], kRing[i][1], kRing[i][2], range, t_us, true};
  return in;
}

// An obstacle straight ahead at distance d from the front of the footprint (0.25 m).
SafetyInput obstacle_ahead(int64_t t_us, float v, float d) {
  SafetyInput in = clear_input(t_us, v, 0);
  for (int i : {3, 4}) in.sonar[i].range_m = 0.25f + d - kRing[i][0];
  return in;
}

class Safety : public ::testing::Test {
 protected:
  void SetUp() override { layer.init(cfg); }
  SafetyConfig cfg;
  SafetyLayer layer;
};

TEST_F(Safety, PassesWhenClear) {
  const SafetyOutput o = layer.filter(clear_input(1000, 0.4f, 0.1f));
  EXPECT_EQ(o.action, SafetyAction::pass);
  EXPECT_FLOAT_EQ(o.v_mps, 0.4f);
  EXPECT_FLOAT_EQ(o.w_radps, 0.1f);
  EXPECT_EQ(layer.protective_stops(), 0u);
}

TEST_F(Safety, SpeedLimitShrinksLinearlyWithFreeDistance) {
  float last = 1e9f;
  for (float d = 1.1f; d > 0.4f; d -= 0.1f) {
    SafetyLayer l;
    l.init(cfg);
    const SafetyOutput o = l.filter(obstacle_ahead(1000, 0.5f, d));
    // Expected limit: max * (free - stop) / (slow - stop), free measured to 2 cm.
    const float lim = cfg.max_speed_mps * (o.free_m - cfg.stop_distance_m) / (cfg.slow_distance_m - cfg.stop_distance_m);
    EXPECT_NEAR(o.free_m, d, 0.03f) << d;
    EXPECT_NEAR(o.v_mps, std::min(0.5f, lim), 1e-4f) << d;
    EXPECT_LE(o.v_mps, last);
    EXPECT_EQ(o.action, SafetyAction::slow) << d;
    last = o.v_mps;
  }
}

TEST_F(Safety, ProtectiveStopBelowStopDistanceThenHoldOffUntilClearLongEnough) {
  SafetyOutput o = layer.filter(obstacle_ahead(1000, 0.3f, 0.30f));
  EXPECT_EQ(o.action, SafetyAction::stop);
  EXPECT_EQ(o.reason, SafetyReason::sonar_obstacle);
  EXPECT_EQ(o.v_mps, 0.0f);
  EXPECT_EQ(o.w_radps, 0.0f);
  EXPECT_EQ(layer.protective_stops(), 1u);
  // The obstacle goes away: the layer holds for clear_hold_us, then passes.
  int64_t t = 2000;
  o = layer.filter(clear_input(t, 0.3f, 0));
  EXPECT_EQ(o.action, SafetyAction::hold);
  EXPECT_EQ(o.v_mps, 0.0f);
  t += cfg.clear_hold_us - 1000;
  o = layer.filter(clear_input(t, 0.3f, 0));
  EXPECT_EQ(o.action, SafetyAction::hold);
  t += 2000;
  o = layer.filter(clear_input(t, 0.3f, 0));
  EXPECT_EQ(o.action, SafetyAction::pass);
  EXPECT_FLOAT_EQ(o.v_mps, 0.3f);
  // An obstacle reappearing during the hold restarts the clear timer.
  o = layer.filter(obstacle_ahead(t + 1000, 0.3f, 0.2f));
  EXPECT_EQ(o.action, SafetyAction::stop);
  EXPECT_EQ(layer.protective_stops(), 2u);
  SafetyEvent ev[8];
  const int n = layer.drain_events(ev, 8);
  ASSERT_GE(n, 3);
  EXPECT_EQ(ev[0].action, SafetyAction::stop);
  EXPECT_EQ(ev[1].action, SafetyAction::hold);
}

TEST_F(Safety, StaleOrMissingSonarInTheDirectionOfTravelStops) {
  SafetyInput in = clear_input(1000000, 0.3f, 0);
  in.sonar[4].t_us = 1000000 - cfg.sonar_stale_us - 1;  // one front transducer went quiet
  SafetyOutput o = layer.filter(in);
  EXPECT_EQ(o.action, SafetyAction::stop);
  EXPECT_EQ(o.reason, SafetyReason::sonar_stale);
  // A stale rear transducer does not matter when driving forward.
  SafetyLayer l2;
  l2.init(cfg);
  in = clear_input(1000000, 0.3f, 0);
  in.sonar[11].valid = false;
  EXPECT_EQ(l2.filter(in).action, SafetyAction::pass);
  // No sonar data at all: stop.
  SafetyLayer l3;
  l3.init(cfg);
  in = clear_input(1000000, 0.3f, 0);
  in.n_sonars = 0;
  EXPECT_EQ(l3.filter(in).action, SafetyAction::stop);
}

TEST_F(Safety, NoEchoIsClearButASilentRingStops) {
  // valid == false with a fresh time stamp: the transducer heard no echo within range.
  SafetyInput in = clear_input(1000000, 0.4f, 0);
  for (int i = 0; i < 16; ++i) in.sonar[i].valid = false;
  EXPECT_EQ(layer.filter(in).action, SafetyAction::pass);
  // Every transducer older than ring_stale_us (the data stopped arriving): stop, whatever the
  // direction, even though each one is younger than sonar_stale_us.
  SafetyLayer l2;
  l2.init(cfg);
  in = clear_input(1000000, 0.4f, 0);
  for (int i = 0; i < 16; ++i) in.sonar[i].t_us = 1000000 - cfg.ring_stale_us - 1;
  SafetyOutput o = l2.filter(in);
  EXPECT_EQ(o.action, SafetyAction::stop);
  EXPECT_EQ(o.reason, SafetyReason::sonar_stale);
  in.v_mps = 0.0f;
  in.w_radps = 0.5f;
  EXPECT_EQ(l2.filter(in).action, SafetyAction::stop) << "rotation too";
  // One transducer fresh keeps the ring alive.
  SafetyLayer l3;
  l3.init(cfg);
  in.v_mps = 0.4f;
  in.w_radps = 0.0f;
  in.sonar[8].t_us = 1000000;
  EXPECT_EQ(l3.filter(in).action, SafetyAction::pass);
}

TEST_F(Safety, ALastingStopIsABlockedPath) {
  int64_t t = 1000000;
  SafetyOutput o = layer.filter(obstacle_ahead(t, 0.3f, 0.2f));
  ASSERT_EQ(o.action, SafetyAction::stop);
  EXPECT_FALSE(layer.path_blocked(t));
  for (; t < 1000000 + cfg.blocked_after_us - 100000; t += 33000) layer.filter(obstacle_ahead(t, 0.3f, 0.2f));
  EXPECT_FALSE(layer.path_blocked(t));
  // The obstacle leaves: the hold counts as part of the same stop.
  for (int i = 0; i < 10; ++i, t += 33000) layer.filter(clear_input(t, 0.3f, 0));
  EXPECT_TRUE(layer.path_blocked(t));
  EXPECT_EQ(layer.blocked_episodes(), 1u);
  // Moving again ends it.
  for (int i = 0; i < 40; ++i, t += 33000) layer.filter(clear_input(t, 0.3f, 0));
  EXPECT_EQ(layer.last_action(), SafetyAction::pass);
  EXPECT_FALSE(layer.path_blocked(t));
  EXPECT_EQ(layer.protective_stops(), 1u);
  EXPECT_EQ(layer.interventions(), 1u) << "the stop and its hold are one intervention";
}

TEST_F(Safety, WithSonarsTheVisionCueSlowsButDoesNotStop) {
  SafetyInput in = clear_input(1000, 0.5f, 0);
  in.vision_valid = true;
  in.vision_free_m = 0.1f;  // e.g. a false detection: sonars see nothing
  SafetyOutput o = layer.filter(in);
  EXPECT_EQ(o.action, SafetyAction::slow);
  EXPECT_EQ(o.reason, SafetyReason::vision_obstacle);
  EXPECT_GT(o.v_mps, 0.0f);
  EXPECT_LT(o.v_mps, 0.05f);
  SafetyLayer l2;
  l2.init(cfg);
  in.vision_free_m = 0.8f;
  o = l2.filter(in);
  EXPECT_EQ(o.action, SafetyAction::slow);
  EXPECT_NEAR(o.v_mps, cfg.max_speed_mps * (0.8f - cfg.stop_distance_m) / (cfg.slow_distance_m - cfg.stop_distance_m), 0.02f);
}

TEST_F(Safety, RearSonarsUsedWhenReversing) {
  SafetyInput in = clear_input(1000, -0.2f, 0);
  for (int i : {11, 12}) in.sonar[i].range_m = 0.1f;  // something close behind
  SafetyOutput o = layer.filter(in);
  EXPECT_EQ(o.action, SafetyAction::stop);
  // ...but the same echo does not stop forward travel.
  SafetyLayer l2;
  l2.init(cfg);
  in.v_mps = 0.2f;
  EXPECT_EQ(l2.filter(in).action, SafetyAction::pass);
}

TEST_F(Safety, ArcAndRotationSweepTheFootprint) {
  // An obstacle ahead-left: straight travel is clear of it, a left arc runs into it.
  SafetyInput in = clear_input(1000, 0.3f, 0);
  in.sonar[1].range_m = 0.35f;  // 50 deg left, about 0.34 m ahead and 0.39 m left
  SafetyOutput straight = layer.filter(in);
  EXPECT_EQ(straight.action, SafetyAction::pass);
  SafetyLayer l2;
  l2.init(cfg);
  in.w_radps = 1.5f;  // tight left arc
  EXPECT_LT(l2.filter(in).free_m, straight.free_m);
  // Rotation in place with a wall within the swept circle is stopped; a clear sweep passes.
  SafetyLayer l3;
  l3.init(cfg);
  SafetyInput rot = clear_input(1000, 0.0f, 0.8f);
  rot.sonar[0].range_m = 0.08f;  // 90 deg left, touching the corner's sweep
  EXPECT_EQ(l3.filter(rot).action, SafetyAction::stop);
  SafetyLayer l4;
  l4.init(cfg);
  EXPECT_EQ(l4.filter(clear_input(1000, 0.0f, 0.8f, 0.5f)).action, SafetyAction::pass);
}

// The range transducer i sees of a straight wall through (qx, qy) along (ux, uy) (body
// frame): the nearest of 7 rays across its 30 degree cone, like the simulated sonars; a
// negative value when nothing is within 5 m.
float wall_range(int i, float qx, float qy, float ux, float uy) {
  float best = 1e9f;
  for (int k = 0; k < 7; ++k) {
    const float h = (kRing[i][2] - 15.0f + 5.0f * static_cast<float>(k)) * 0.017453292f;
    const float dx = std::cos(h), dy = std::sin(h);
    const float den = dx * uy - dy * ux;
    if (std::fabs(den) < 1e-6f) continue;
    const float t = ((qx - kRing[i][0]) * uy - (qy - kRing[i][1]) * ux) / den;
    if (t > 0.0f) best = std::min(best, t);
  }
  return best < 5.0f ? best : -1.0f;
}

TEST_F(Safety, AnObliqueWallIsNotAnObstacleAheadOnceOtherReadingsSeeThroughThePath) {
  // A wall on the right at 30 degrees to the heading that the footprint's front corner meets
  // after 0.50 m from the final pose. The robot drives 0.6 m towards it at 0.3 m/s and the
  // ring fires like the P3-AT's (one front and one rear transducer every 40 ms). The whole
  // arc (no odometry: no memory) puts the right-front echoes on their centre lines too; with
  // odometry the earlier readings see through those points, and the free distance never
  // exceeds the true one.
  const float s30 = 0.5f, c30 = 0.8660254f;
  const float qx = 0.25f, qy = -0.245f - 0.25f / c30;  // at x = 0.75 the wall is at the corner's y
  float last[2] = {0, 0};
  for (int odom = 0; odom < 2; ++odom) {
    SafetyLayer l;
    l.init(cfg);
    SafetyInput in = clear_input(1000, 0.3f, 0);
    in.odom_valid = odom == 1;
    int call = 0;
    for (int64_t t = 1000; t < 2000000; t += 40000, ++call) {
      const float xo = -0.6f + 0.3f * static_cast<float>(t) * 1e-6f;
      if (xo > 0.0f) break;
      in.t_us = t;
      in.odom_x_m = xo;
      for (int i = 0; i < 16; ++i) {
        if (call >= 8 && i % 8 != call % 8) continue;
        const float r = wall_range(i, qx - xo, qy, c30, s30);
        in.sonar[i].t_us = t;
        in.sonar[i].valid = r > 0.0f;
        in.sonar[i].range_m = r > 0.0f ? r : 5.0f;
      }
      const SafetyOutput o = l.filter(in);
      EXPECT_LE(o.free_m, 0.50f - xo + 0.03f) << "beyond the true free distance at x " << xo;
      last[odom] = o.free_m;
    }
    EXPECT_EQ(l.protective_stops(), 0u) << odom;
  }
  EXPECT_GT(last[1], last[0] + 0.05f) << "memory " << last[1] << " vs whole arcs " << last[0];
}

TEST_F(Safety, ABoxAheadIsStillStoppedForWithOdometry) {
  // The readings that see past the box's sides must not remove the box itself.
  for (float d : {0.30f, 0.60f}) {
    SafetyLayer l;
    l.init(cfg);
    SafetyOutput o{};
    for (int64_t t = 1000; t < 1000000; t += 33000) {
      SafetyInput in = obstacle_ahead(t, 0.3f, d);
      in.odom_valid = true;
      o = l.filter(in);
    }
    EXPECT_NEAR(o.free_m, d, 0.03f) << d;
    if (d < cfg.stop_distance_m) {
      EXPECT_EQ(o.action, SafetyAction::stop) << d;
    }
  }
}

TEST_F(Safety, ReadingsArePlacedWhereTheyWereTaken) {
  // An echo taken 0.3 m ago (odometry) is 0.3 m nearer now: the free distance says so.
  SafetyInput in = obstacle_ahead(1000, 0.3f, 1.0f);
  in.odom_valid = true;
  (void)layer.filter(in);
  for (int i = 0; i < 16; ++i) in.sonar[i].t_us = 1000;  // no new reading since
  in.t_us = 120000;  // within the ring's 150 ms
  in.odom_x_m = 0.3;
  const SafetyOutput o = layer.filter(in);
  EXPECT_NEAR(o.free_m, 0.7f, 0.03f);
}

TEST_F(Safety, VisionCueAloneWhenTheBaseHasNoSonars) {
  cfg.require_sonar = false;
  layer.init(cfg);
  SafetyInput in;
  in.t_us = 1000;
  in.v_mps = 0.4f;
  in.vision_valid = true;
  in.vision_free_m = 0.2f;
  SafetyOutput o = layer.filter(in);
  EXPECT_EQ(o.action, SafetyAction::stop);
  EXPECT_EQ(o.reason, SafetyReason::vision_obstacle);
  SafetyLayer l2;
  l2.init(cfg);
  in.vision_free_m = 3.0f;
  EXPECT_EQ(l2.filter(in).action, SafetyAction::pass);
}

TEST_F(Safety, NonFiniteCommandsBecomeZeroAndSpeedIsClamped) {
  SafetyOutput o = layer.filter(clear_input(1000, NAN, INFINITY));
  EXPECT_EQ(o.v_mps, 0.0f);
  EXPECT_EQ(o.w_radps, 0.0f);
  o = layer.filter(clear_input(2000, 9.0f, 0));
  EXPECT_FLOAT_EQ(o.v_mps, cfg.max_speed_mps);
}


// sonar_free_ahead: the straight path's free distance from the sonars alone, capped at
// max_m; echoes beside the path do not shorten it, the vision cue is left out, a stale
// forward transducer makes it 0.
TEST_F(Safety, SonarFreeAheadSeesOnlyTheStraightPathAndIgnoresTheVisionCue) {
  EXPECT_FLOAT_EQ(layer.sonar_free_ahead(clear_input(1000, 0, 0), 3.0f), 3.0f);
  EXPECT_NEAR(layer.sonar_free_ahead(obstacle_ahead(1000, 0, 1.0f), 3.0f), 1.0f, 0.02f);
  SafetyInput wall = clear_input(1000, 0, 0);
  for (int i : {0, 15}) wall.sonar[i].range_m = 0.3f;  // a wall alongside, 0.3 m from the side
  EXPECT_FLOAT_EQ(layer.sonar_free_ahead(wall, 3.0f), 3.0f);
  SafetyInput seen = clear_input(1000, 0.3f, 0);
  seen.vision_valid = true;
  seen.vision_free_m = 0.5f;
  EXPECT_FLOAT_EQ(layer.sonar_free_ahead(seen, 3.0f), 3.0f);
  SafetyInput stale = clear_input(2'000'000, 0, 0);
  stale.sonar[3].t_us = 1000;
  EXPECT_FLOAT_EQ(layer.sonar_free_ahead(stale, 3.0f), 0.0f);
  EXPECT_FLOAT_EQ(layer.sonar_free_ahead(clear_input(1000, 0, 0), std::nanf("")), 0.0f);
}

// room_to_rotate: a wall alongside (the left side transducers 0 and 15, at y = 0.136 m,
// reading the distance to it) leaves room to turn in place only when it is beyond the circle
// the corners sweep (0.350 m from the centre) plus the margin; a stale transducer is an
// obstacle at the robot; the query changes nothing in filter().
TEST_F(Safety, RoomToRotateNeedsTheCornerCircleClearOfWalls) {
  const float corner = std::sqrt(0.25f * 0.25f + 0.245f * 0.245f);
  auto wall_left = [](float y_wall) {
    SafetyInput in = clear_input(1000, 0.0f, 0.0f);
    for (int i : {0, 15}) in.sonar[i].range_m = y_wall - 0.136f;
    return in;
  };
  EXPECT_TRUE(layer.room_to_rotate(clear_input(1000, 0, 0), 0.17f));
  // Side clearance 0.2 m (wall at y = 0.445 m): the footprint's side is clear, its corners not.
  EXPECT_FALSE(layer.room_to_rotate(wall_left(0.445f), 0.17f));
  EXPECT_TRUE(layer.room_to_rotate(wall_left(0.445f), 0.05f));
  EXPECT_FALSE(layer.room_to_rotate(wall_left(corner + 0.15f), 0.17f));
  EXPECT_TRUE(layer.room_to_rotate(wall_left(corner + 0.20f), 0.17f));
  // Negative or non-finite margins count as 0.
  EXPECT_FALSE(layer.room_to_rotate(wall_left(corner - 0.01f), -1.0f));
  EXPECT_FALSE(layer.room_to_rotate(wall_left(corner - 0.01f), std::nanf("")));
  SafetyInput stale = clear_input(2'000'000, 0, 0);
  stale.sonar[7].t_us = 1000;  // silent for 2 s
  EXPECT_FALSE(layer.room_to_rotate(stale, 0.0f));
  const SafetyOutput o = layer.filter(clear_input(1000, 0.4f, 0.0f));
  EXPECT_EQ(o.action, SafetyAction::pass);
  EXPECT_EQ(layer.interventions(), 0u);
}


// SafetyOutput::sonar_free_m: the free distance from the sonars alone, beside free_m (which
// takes the vision cue in): the explorer's wall guard reads it.
TEST_F(Safety, SonarFreeLeavesTheVisionCueOut) {
  SafetyInput in = obstacle_ahead(1000, 0.3f, 1.0f);
  in.vision_valid = true;
  in.vision_free_m = 0.6f;  // nearer than the echo (and above the floor, stop + margin)
  SafetyOutput o = layer.filter(in);
  EXPECT_EQ(o.reason, SafetyReason::vision_obstacle);
  EXPECT_NEAR(o.free_m, 0.6f, 0.03f);
  EXPECT_NEAR(o.sonar_free_m, 1.0f, 0.03f) << "the echo's, not the vision cue's";
  // Nothing the sonars see ahead: lookahead_m, whatever the vision cue says.
  SafetyLayer l2;
  l2.init(cfg);
  SafetyInput clear = clear_input(1000, 0.3f, 0);
  clear.vision_valid = true;
  clear.vision_free_m = 0.6f;
  o = l2.filter(clear);
  EXPECT_NEAR(o.free_m, 0.6f, 0.03f);
  EXPECT_FLOAT_EQ(o.sonar_free_m, cfg.lookahead_m);
  // The echo nearer than the vision obstacle: both are the echo's.
  SafetyLayer l3;
  l3.init(cfg);
  in = obstacle_ahead(1000, 0.3f, 0.5f);
  in.vision_valid = true;
  in.vision_free_m = 1.5f;
  o = l3.filter(in);
  EXPECT_NEAR(o.free_m, 0.5f, 0.03f);
  EXPECT_NEAR(o.sonar_free_m, 0.5f, 0.03f);
}

// sonar_free_along: the query the wall guard asks before the command goes out; the same as
// filter()'s sonar_free_m for the same input.
TEST_F(Safety, SonarFreeAlongIsTheFiltersSonarFree) {
  struct Cmd {
    float v, w;
  };
  for (const Cmd c : {Cmd{0.3f, 0.0f}, Cmd{0.3f, 0.8f}, Cmd{0.3f, -0.8f}, Cmd{-0.2f, 0.0f}, Cmd{9.0f, 0.0f}, Cmd{9.0f, 2.0f},
                      Cmd{0.0f, 0.8f}, Cmd{0.0f, -0.8f}, Cmd{0.0f, 0.0f}}) {
    SCOPED_TRACE(testing::Message() << "v " << c.v << " w " << c.w);
    SafetyInput in = obstacle_ahead(1000, c.v, 0.7f);
    in.w_radps = c.w;
    for (int i : {11, 12}) in.sonar[i].range_m = 0.4f;  // something behind
    in.sonar[1].range_m = 0.3f;                          // and ahead-left
    in.vision_valid = true;
    in.vision_free_m = 0.5f;
    SafetyLayer l;
    l.init(cfg);
    const SafetyOutput o = l.filter(in);
    EXPECT_FLOAT_EQ(l.sonar_free_along(in), o.sonar_free_m);
  }
  // The values themselves: ahead the echo's distance, behind the rear echo's.
  SafetyLayer l;
  l.init(cfg);
  SafetyInput in = obstacle_ahead(1000, 0.3f, 0.7f);
  for (int i : {11, 12}) in.sonar[i].range_m = 0.4f;
  (void)l.filter(in);
  const uint32_t slowed = l.interventions();
  EXPECT_NEAR(l.sonar_free_along(in), 0.7f, 0.03f);
  in.v_mps = -0.2f;
  EXPECT_NEAR(l.sonar_free_along(in), 0.4f, 0.05f);
  EXPECT_EQ(l.interventions(), slowed) << "queries change nothing";
  EXPECT_EQ(l.last_action(), SafetyAction::slow);
}

// Rotation in place: 0 when an echo lies within the circle the corners sweep (a wall 0.30 m
// left of the centre: the side is clear of it, the corners come within 0.35 m), else
// lookahead_m; the straight path beside that wall is clear.
TEST_F(Safety, SonarFreeAlongARotationIsTheSweep) {
  SafetyInput wall = clear_input(1000, 0.0f, 0.8f);
  for (int i : {0, 15}) wall.sonar[i].range_m = 0.30f - 0.136f;
  (void)layer.filter(wall);
  EXPECT_FLOAT_EQ(layer.sonar_free_along(wall), 0.0f);
  wall.w_radps = -0.8f;
  EXPECT_FLOAT_EQ(layer.sonar_free_along(wall), 0.0f);
  wall.v_mps = 0.3f;
  wall.w_radps = 0.0f;
  EXPECT_FLOAT_EQ(layer.sonar_free_along(wall), cfg.lookahead_m) << "straight on beside the wall";
  SafetyLayer l2;
  l2.init(cfg);
  const SafetyInput clear = clear_input(1000, 0.0f, 0.8f, 0.5f);
  (void)l2.filter(clear);
  EXPECT_FLOAT_EQ(l2.sonar_free_along(clear), cfg.lookahead_m);
}

// Not known (-1): a stale transducer limits the path (the layer's own stop), or the ring has
// not reported in full yet.
TEST_F(Safety, SonarFreeAlongIsUnknownWhenStaleOrBeforeTheRingReported) {
  SafetyInput in = clear_input(2'000'000, 0.3f, 0.0f);
  in.sonar[3].t_us = 1000;  // a front transducer silent for 2 s
  (void)layer.filter(in);
  EXPECT_FLOAT_EQ(layer.sonar_free_along(in), -1.0f);
  in.v_mps = -0.2f;  // reversing: the front transducer does not matter
  EXPECT_FLOAT_EQ(layer.sonar_free_along(in), cfg.lookahead_m);
  in.v_mps = 0.0f;   // rotating: every transducer does
  in.w_radps = 0.5f;
  EXPECT_FLOAT_EQ(layer.sonar_free_along(in), -1.0f);

  SafetyLayer fresh;
  fresh.init(cfg);
  EXPECT_FLOAT_EQ(fresh.sonar_free_along(clear_input(1000, 0.3f, 0.0f)), -1.0f) << "no filter() yet";
  SafetyInput partial = clear_input(1000, 0.3f, 0.0f);
  partial.sonar[5].t_us = 0;  // not reported yet
  EXPECT_EQ(fresh.filter(partial).reason, SafetyReason::starting);
  EXPECT_FLOAT_EQ(fresh.sonar_free_along(clear_input(34000, 0.3f, 0.0f)), -1.0f);
  (void)fresh.filter(clear_input(67000, 0.3f, 0.0f));
  EXPECT_FLOAT_EQ(fresh.sonar_free_along(clear_input(67000, 0.3f, 0.0f)), cfg.lookahead_m);

  // No sonars at all (the base reports none): not known, whatever the vision cue sees.
  SafetyLayer none;
  none.init(cfg);
  SafetyInput blind;
  blind.t_us = 1000;
  blind.v_mps = 0.3f;
  blind.vision_valid = true;
  blind.vision_free_m = 3.0f;
  (void)none.filter(blind);
  EXPECT_FLOAT_EQ(none.sonar_free_along(blind), -1.0f);
}

// observe(): the query sees a new reading (as its echo arc) and the new odometry pose before
// the next filter(), which then does not take the reading in twice.
TEST_F(Safety, ObserveMakesANewReadingVisibleToTheQuery) {
  (void)layer.filter(clear_input(1000, 0.3f, 0.0f));
  // Transducer 2 (30 deg left) hears an echo at 0.5 m: its centre line passes left of the
  // path, the right edge of its cone (15 deg) crosses it 0.38 m ahead of the footprint.
  SafetyInput next = clear_input(34000, 0.3f, 0.0f);
  next.sonar[2].range_m = 0.5f;
  const float before = layer.sonar_free_along(next);
  layer.observe(next);
  const float after = layer.sonar_free_along(next);
  EXPECT_FLOAT_EQ(before, cfg.lookahead_m);
  EXPECT_NEAR(after, 0.38f, 0.03f);
  const SafetyOutput o = layer.filter(next);
  EXPECT_FLOAT_EQ(o.sonar_free_m, after);
  SafetyLayer ref;  // the same readings through filter() alone
  ref.init(cfg);
  (void)ref.filter(clear_input(1000, 0.3f, 0.0f));
  const SafetyOutput r = ref.filter(next);
  EXPECT_FLOAT_EQ(o.free_m, r.free_m);
  EXPECT_EQ(o.action, r.action);

  // With odometry: an echo 1 m ahead, then 0.3 m driven without a new reading.
  SafetyLayer l;
  l.init(cfg);
  SafetyInput in = obstacle_ahead(1000, 0.3f, 1.0f);
  in.odom_valid = true;
  (void)l.filter(in);
  in.t_us = 120000;  // within the ring's 150 ms
  in.odom_x_m = 0.3;
  in.odom_t_us = 120000;
  EXPECT_NEAR(l.sonar_free_along(in), 1.0f, 0.03f) << "the pose of the last filter()";
  l.observe(in);
  EXPECT_NEAR(l.sonar_free_along(in), 0.7f, 0.03f);
  EXPECT_NEAR(l.filter(in).sonar_free_m, 0.7f, 0.03f);
}

}  // namespace
}  // namespace lrnav
