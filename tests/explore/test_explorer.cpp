// SPDX-License-Identifier: MIT
// Every transition of the exploration state machine, driven by scripted perception and a
// kinematic robot that integrates the explorer's own commands into odometry (REP-103).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "core/explorer.h"

namespace {

using namespace lrnav::explore;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Entropy of the scripted world: high towards open directions (absolute odometric theta, CCW),
// low towards walls.
struct Scene {
  std::vector<double> open_theta;  // radians, CCW
  float h_open = 5.0f, h_wall = 3.0f;
  float entropy(double theta) const {
    for (double o : open_theta)
      if (std::fabs(wrap_pi(theta - o)) < 20.0 * kDeg) return h_open;
    return h_wall;
  }
};

struct Harness {
  Explorer ex;
  ExplorerConfig cfg;
  int64_t t = 1'000'000;
  int64_t dt = 33'333;
  Odom odom;
  Percept p;
  bool stalled = false;
  bool inhibited = false;
  bool blocked = false;   // the safety layer's lasting protective stop
  bool room = true;       // the safety layer's room_to_rotate
  bool stopped = false;   // the safety layer stops the robot now
  bool rotates = true;    // the base obeys w
  bool translates = true; // the base obeys v
  Command cmd;
  std::vector<Transition> log;
  std::function<void(Harness&)> script;  // updates p before each step
  // The wall guard's hook (ExplorerConfig::path_free), installed with sonar_hook: the sonars'
  // free distance along a command (v, w); unset: -1 (not known).
  std::function<float(float v, float w)> free_fn;
  static float path_free(void* ctx, float v, float w) {
    const auto* h = static_cast<const Harness*>(ctx);
    return h->free_fn ? h->free_fn(v, w) : -1.0f;
  }

  explicit Harness(ExplorerConfig c = {}, bool sonar_hook = false) : cfg(c) {
    if (sonar_hook) {
      cfg.path_free = &Harness::path_free;
      cfg.path_free_ctx = this;
    }
    EXPECT_TRUE(ex.init(cfg).ok());
    ex.reset(t);
    p = corridor(10.0f);
  }
  Harness(const Harness&) = delete;  // the hook's context is this harness
  Harness& operator=(const Harness&) = delete;
  static Percept corridor(float dist, float heading = 0.0f) {
    Percept q;
    q.valid = q.heading_valid = q.distance_valid = true;
    q.heading_deg = heading;
    q.distance_m = dist;
    // Facing an end wall closer than 2.5 m the frame is mostly wall: its entropy drops
    // (a short distance with the corridor's entropy is a false end, open_ahead_*).
    q.entropy = dist < 2.5f ? 3.4f : 5.2f;
    return q;
  }
  void step() {
    if (script) script(*this);
    Input in;
    in.t_us = t;
    in.percept = p;
    in.odom = odom;
    in.base_stalled = stalled;
    in.motion_inhibited = inhibited;
    in.path_blocked = blocked;
    in.room_to_rotate = room;
    in.path_stopped = stopped;
    cmd = ex.step(in);
    const double s = static_cast<double>(dt) * 1e-6;
    odom.v_mps = translates ? cmd.v_mps : 0.0f;
    odom.w_radps = rotates ? cmd.w_radps : 0.0f;
    odom.theta_rad = wrap_pi(odom.theta_rad + odom.w_radps * s);
    odom.x_m += odom.v_mps * s * std::cos(odom.theta_rad);
    odom.y_m += odom.v_mps * s * std::sin(odom.theta_rad);
    t += dt;
    Transition tr;
    while (ex.pop_transition(tr)) log.push_back(tr);
  }
  void run(double seconds) {
    const int n = static_cast<int>(seconds * 1e6 / static_cast<double>(dt));
    for (int i = 0; i < n; ++i) step();
  }
  // Steps until the state is s; false after max_s.
  bool run_until(State s, double max_s = 30.0) {
    const int n = static_cast<int>(max_s * 1e6 / static_cast<double>(dt));
    for (int i = 0; i < n; ++i) {
      if (ex.state() == s) return true;
      step();
    }
    return ex.state() == s;
  }
  const Transition* last() const { return log.empty() ? nullptr : &log.back(); }
  bool saw(State from, State to, Reason r) const {
    for (const auto& tr : log)
      if (tr.from == from && tr.to == to && tr.reason == r) return true;
    return false;
  }
  // Drive from startup into follow.
  void to_follow() {
    ASSERT_TRUE(run_until(State::follow, 2.0));
    run(cfg.follow_settle_s + 0.1);
  }
};

// --- startup ---------------------------------------------------------------------------

TEST(Explorer, StartupToFollowOnValidPerception) {
  Harness h;
  for (int i = 0; i < h.cfg.startup_valid_frames; ++i) {
    EXPECT_EQ(h.ex.state(), State::startup);
    EXPECT_EQ(h.cmd.v_mps, 0.0f);
    h.step();
  }
  EXPECT_EQ(h.ex.state(), State::follow);
  ASSERT_NE(h.last(), nullptr);
  EXPECT_EQ(h.last()->from, State::startup);
  EXPECT_EQ(h.last()->reason, Reason::perception_ready);
  EXPECT_STREQ(reason_name(h.last()->reason), "perception_ready");
  EXPECT_STREQ(state_name(h.ex.state()), "follow");
}

TEST(Explorer, StartupTimeoutRecovers) {
  Harness h;
  h.p.valid = false;
  ASSERT_TRUE(h.run_until(State::recover, 5.0));
  EXPECT_TRUE(h.saw(State::startup, State::recover, Reason::startup_timeout));
  EXPECT_GE(static_cast<double>(h.last()->t_us - 1'000'000) * 1e-6, h.cfg.startup_timeout_s);
}

TEST(Explorer, StartupAtTheEndStops) {
  Harness h;
  h.p = Harness::corridor(1.2f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 1.0));
  EXPECT_TRUE(h.saw(State::startup, State::stop_at_end, Reason::started_at_end));
}

TEST(Explorer, StartupFacingAWallRecovers) {
  Harness h;
  h.p = Harness::corridor(0.5f);
  ASSERT_TRUE(h.run_until(State::recover, 1.0));
  EXPECT_TRUE(h.saw(State::startup, State::recover, Reason::facing_wall));
}

// --- follow ----------------------------------------------------------------------------

TEST(Explorer, FollowSteersBackTowardsTheAxisAndTheCentre) {
  // The scripted heading jumps from +10 to -10 deg with no rotation: the pull rejection
  // (its own tests below) would hold the heading; this one tests the steering's signs.
  ExplorerConfig c;
  c.pull_reject_deg = 0.0f;
  Harness h(c);
  h.to_follow();
  h.p = Harness::corridor(10.0f, 10.0f);  // turned 10 deg right of the axis
  h.run(0.5);
  EXPECT_GT(h.cmd.w_radps, 0.0f) << "turned right must give a CCW (left) correction";
  h.p = Harness::corridor(10.0f, -10.0f);
  h.run(0.5);
  EXPECT_LT(h.cmd.w_radps, 0.0f);
  h.p = Harness::corridor(10.0f, 0.0f);
  h.p.lateral_valid = true;
  h.p.lateral_m = 0.3f;  // right of the centre line
  h.p.width_m = 2.0f;
  h.run(0.5);
  EXPECT_TRUE(h.ex.lateral_known());
  EXPECT_NEAR(h.ex.lateral_m(), 0.3f, 0.05f);
  EXPECT_GT(h.cmd.w_radps, 0.0f) << "right of the centre must steer left";
  for (int k = 0; k <= 30; ++k) {  // the robot drifts over to the left of the centre line
    h.p.lateral_m = 0.3f - 0.6f * static_cast<float>(k) / 30.0f;
    h.step();
  }
  h.run(0.5);
  EXPECT_LT(h.ex.lateral_m(), -0.15f);
  EXPECT_LT(h.cmd.w_radps, 0.0f);
}

TEST(Explorer, LateralCueRejectsImplausibleAndOutlyingMeasurements) {
  Harness h;
  h.to_follow();
  h.p.lateral_valid = true;
  h.p.lateral_m = 0.6f;
  h.p.width_m = 6.0f;  // wider than any corridor: not a corridor's two walls
  h.run(0.5);
  EXPECT_FALSE(h.ex.lateral_known());
  h.p.width_m = 2.0f;
  h.p.lateral_m = 1.2f;  // outside the corridor
  h.run(0.5);
  EXPECT_FALSE(h.ex.lateral_known());
  h.p.lateral_m = 0.1f;
  h.run(0.5);
  ASSERT_TRUE(h.ex.lateral_known());
  // A burst of outliers (an opening beside the robot moves one boundary) is gated out.
  h.p.lateral_m = -0.7f;
  for (int i = 0; i < h.cfg.lateral_resync_frames - 2; ++i) h.step();
  EXPECT_GT(h.ex.lateral_m(), -0.1f);
  // A lasting disagreement restarts the estimate from the measurements.
  h.run(1.0);
  EXPECT_LT(h.ex.lateral_m(), -0.5f);
}

TEST(Explorer, EndCheckByOdometryIgnoresADistanceThatDoesNotFall) {
  ExplorerConfig c;
  c.end_check_m = 0.6f;
  Harness h(c);
  h.to_follow();
  h.p = Harness::corridor(1.4f);  // stuck at 1.4 m while the robot drives on: no wall
  h.run(4.0);
  EXPECT_EQ(h.ex.state(), State::follow);
  EXPECT_FALSE(h.ex.end_consistent());
  const double wall = h.odom.x_m + 3.0;
  h.script = [wall](Harness& hh) { hh.p = Harness::corridor(static_cast<float>(wall - hh.odom.x_m)); };
  ASSERT_TRUE(h.run_until(State::approach, 20.0));
  EXPECT_TRUE(h.saw(State::follow, State::approach, Reason::end_detected));
  EXPECT_GT(wall - h.odom.x_m, 1.0);
}

TEST(Explorer, FollowRespectsLimitsAndSlowsNearTheEnd) {
  ExplorerConfig c;
  c.max_speed_mps = 0.3f;
  c.max_turn_dps = 20.0f;
  c.scan_turn_dps = 15.0f;
  c.fuse_odometry = false;  // the scripted heading does not follow the robot's turning
  Harness h(c);
  h.to_follow();
  h.run(2.0);
  EXPECT_NEAR(h.cmd.v_mps, 0.3f, 1e-4f);
  h.p = Harness::corridor(10.0f, 25.0f * 0.9f);  // big heading error: w saturates
  h.run(1.0);
  EXPECT_LE(std::fabs(h.cmd.w_radps), static_cast<float>(20.0 * kDeg) + 1e-5f);
  EXPECT_GT(std::fabs(h.cmd.w_radps), static_cast<float>(19.0 * kDeg));
  EXPECT_LT(h.cmd.v_mps, 0.1f) << "large heading error: turn before driving";
  h.p = Harness::corridor(2.25f);  // half way into the slow zone
  h.run(1.5);
  EXPECT_NEAR(h.cmd.v_mps, 0.3f * 0.5f, 0.01f);
  h.p.heading_valid = true;
  h.p.heading_deg = NAN;  // garbage must not leak into the command
  h.step();
  EXPECT_TRUE(std::isfinite(h.cmd.w_radps));
}

TEST(Explorer, FollowRejectsHeadingBurstsOdometryContradicts) {
  ExplorerConfig c;
  c.side_probe_interval_m = 0.0f;
  Harness h(c);
  h.to_follow();
  h.run(2.0);  // perception and odometry agree: the snapped frame is aligned
  h.p = Harness::corridor(10.0f, 20.0f);  // a burst of 20 deg estimates while odometry says 0
  h.step();
  h.step();
  EXPECT_NEAR(h.cmd.w_radps, 0.0f, 0.02f) << "an outlier must not steer";
  EXPECT_GT(h.ex.stats().heading_outliers, 0u);
  // The disagreement lasts: the perception wins and the robot turns towards its axis.
  float max_w = 0.0f;
  for (int i = 0; i < h.cfg.heading_resync_frames - 5; ++i) {
    h.step();
    max_w = std::max(max_w, h.cmd.w_radps);
  }
  EXPECT_LT(max_w, 0.02f) << "no steering on the outlier before the re-sync";
  for (int i = 0; i < 20; ++i) {
    h.step();
    max_w = std::max(max_w, h.cmd.w_radps);
  }
  EXPECT_GT(max_w, 0.05f);
}

// --- pull rejection (ExplorerConfig::pull_*) ----------------------------------------

// Follow on the axis until the anchor of the implied corridor axis is established, then ramp
// the perceived heading to ramp_to_deg over ramp_s while odometry shows no rotation: the
// measures pulled towards an opening.
void pulled_ramp(Harness& h, float ramp_to_deg, double ramp_s) {
  h.to_follow();
  h.run(1.0);
  ASSERT_TRUE(h.ex.pull_anchored());
  const int n = static_cast<int>(ramp_s * 1e6 / static_cast<double>(h.dt));
  for (int k = 1; k <= n; ++k) {
    h.p.heading_deg = ramp_to_deg * static_cast<float>(k) / static_cast<float>(n);
    h.step();
  }
  ASSERT_TRUE(h.ex.heading_pulled());
}

// The pull rejection on (off by default) with its tuned value, without side probes.
ExplorerConfig no_side_probes() {
  ExplorerConfig c;
  c.side_probe_interval_m = 0.0f;
  c.pull_reject_deg = 3.0f;
  c.lateral_on_steered = true;
  return c;
}

TEST(Explorer, APulledHeadingIsHeldFromOdometry) {
  ExplorerConfig c = no_side_probes();
  Harness h(c);
  pulled_ramp(h, -15.0f, 1.0);
  EXPECT_GT(h.ex.stats().pulled_frames, 0u);
  EXPECT_NEAR(h.ex.anchor_heading_deg(), 0.0f, 1.0f) << "the robot did not rotate";
  EXPECT_NEAR(h.cmd.w_radps, 0.0f, 0.03f) << "a pulled heading must not steer";
  EXPECT_GT(h.cmd.v_mps, 0.3f) << "and does not slow the robot for an align turn";
  // The same script without the rule: the robot turns right towards the opening.
  ExplorerConfig off = c;
  off.pull_reject_deg = 0.0f;
  off.fuse_odometry = false;
  Harness g(off);
  g.to_follow();
  g.run(1.0);
  g.p.heading_deg = -15.0f;
  g.step();
  EXPECT_LT(g.cmd.w_radps, -0.1f);
}

TEST(Explorer, TheAnchorFollowsARotationThePerceptionSees) {
  // The robot turns (odometry) and the perceived heading moves with it: no pull.
  ExplorerConfig c = no_side_probes();
  Harness h(c);
  h.to_follow();
  h.run(1.0);
  ASSERT_TRUE(h.ex.pull_anchored());
  h.script = [](Harness& s) {
    // Perceived heading = -(odometric rotation): what an unbiased measure reads.
    s.p.heading_deg = static_cast<float>(-s.odom.theta_rad / kDeg);
  };
  h.odom.theta_rad = 4.0 * kDeg;  // a rotation odometry saw (a bump)
  h.step();
  EXPECT_FALSE(h.ex.heading_pulled());
  EXPECT_LT(h.cmd.w_radps, 0.0f) << "turned left of the axis: steer right on the perception";
}

TEST(Explorer, APullEndsWhenThePerceptionAgreesAgain) {
  ExplorerConfig c = no_side_probes();
  Harness h(c);
  pulled_ramp(h, -15.0f, 1.0);
  h.p.heading_deg = 0.5f;
  h.step();
  EXPECT_FALSE(h.ex.heading_pulled());
}

TEST(Explorer, ALastingPullRestartsTheAnchorFromThePerception) {
  ExplorerConfig c = no_side_probes();
  c.fuse_odometry = false;  // the odometric frame's own re-sync is tested above
  Harness h(c);
  pulled_ramp(h, -15.0f, 1.0);
  h.run(static_cast<double>(c.pull_hold_s) + 0.2);
  EXPECT_GT(h.ex.stats().pull_resyncs, 0u);
  EXPECT_FALSE(h.ex.heading_pulled());
  EXPECT_LT(h.cmd.w_radps, -0.05f) << "after the hold the perception steers again";
}

TEST(Explorer, TheAnchorStartsOnlyFromViewsAlongTheCorridor) {
  ExplorerConfig c = no_side_probes();
  c.fuse_odometry = false;
  Harness h(c);
  h.p.heading_deg = c.pull_anchor_max_deg + 5.0f;
  h.script = [](Harness& s) { s.odom.theta_rad = 0.0; };  // held: the heading stays what it reads
  h.to_follow();
  h.run(1.0);
  EXPECT_FALSE(h.ex.pull_anchored());
  h.p.heading_deg = 0.0f;
  h.run(1.0);
  EXPECT_TRUE(h.ex.pull_anchored());
  // Beyond pull_max_deg there is no verdict: a pull that was not one before is not one now.
  h.p.heading_deg = c.pull_max_deg + 5.0f;
  h.step();
  EXPECT_FALSE(h.ex.heading_pulled());
}

TEST(Explorer, ApproachSteersOnTheAnchorWhenPulled) {
  ExplorerConfig c = no_side_probes();
  Harness h(c);
  pulled_ramp(h, -15.0f, 0.6);
  h.p.distance_m = 1.4f;
  ASSERT_TRUE(h.run_until(State::approach, 1.0));
  h.step();
  EXPECT_TRUE(h.ex.heading_pulled());
  EXPECT_NEAR(h.cmd.w_radps, 0.0f, 0.03f);
}

TEST(Explorer, TheLateralPredictionUsesTheHeldHeading) {
  ExplorerConfig c = no_side_probes();
  Harness h(c);
  h.p.lateral_valid = true;
  h.p.lateral_m = 0.0f;
  h.p.width_m = 2.0f;
  h.to_follow();
  h.run(1.0);
  ASSERT_TRUE(h.ex.lateral_known());
  h.p.lateral_valid = false;  // prediction only from here
  const double x0 = h.odom.x_m;
  pulled_ramp(h, -15.0f, 0.3);
  h.run(2.5);
  ASSERT_TRUE(h.ex.heading_pulled());
  ASSERT_GT(h.odom.x_m - x0, 0.8);
  EXPECT_NEAR(h.ex.lateral_m(), 0.0f, 0.05f) << "a pulled heading must not move the offset";
}

TEST(Explorer, TheAlignTurnWithoutRoomReversesFirst) {
  ExplorerConfig c = no_side_probes();
  c.fuse_odometry = false;
  c.pull_reject_deg = 0.0f;
  c.align_back_off_m = 0.3f;  // off by default (docs/algorithms/explorer.md)
  Harness h(c);
  h.to_follow();
  h.p.heading_deg = c.align_heading_deg + 10.0f;  // far off the axis: align in place
  h.room = false;
  h.rotates = false;  // the heading stays beyond the align limit
  const double x0 = h.odom.x_m;  // where the back-off starts
  h.step();
  EXPECT_EQ(h.ex.stats().align_back_offs, 1u);
  h.run(0.8);  // braking from the follow speed (the command's slew limit)
  EXPECT_LT(h.cmd.v_mps, 0.0f) << "no room to rotate: reverse first";
  EXPECT_NEAR(h.cmd.w_radps, 0.0f, 1e-6f);
  h.run(static_cast<double>(c.align_back_off_m / c.back_off_speed_mps) + 1.5);
  EXPECT_NEAR(h.odom.x_m - x0, -c.align_back_off_m, 0.05);
  EXPECT_GT(h.cmd.w_radps, 0.1f) << "then the align turn";
  EXPECT_NEAR(h.cmd.v_mps, 0.0f, 1e-3f);
  EXPECT_EQ(h.ex.stats().align_back_offs, 1u) << "once per align episode";
  // With room the turn starts at once.
  Harness g(c);
  g.to_follow();
  g.p.heading_deg = c.align_heading_deg + 10.0f;
  g.run(0.3);
  EXPECT_GT(g.cmd.w_radps, 0.1f);
  EXPECT_GE(g.cmd.v_mps, 0.0f);
  EXPECT_EQ(g.ex.stats().align_back_offs, 0u);
}

TEST(Explorer, FollowStopsAtTheEndAfterConfirmation) {
  Harness h;
  h.to_follow();
  h.p = Harness::corridor(1.4f);
  for (int i = 0; i < h.cfg.end_confirm_frames - 1; ++i) h.step();
  EXPECT_EQ(h.ex.state(), State::follow) << "one noisy frame is not an end";
  h.p = Harness::corridor(3.0f);
  h.step();
  h.p = Harness::corridor(1.4f);
  for (int i = 0; i < h.cfg.end_confirm_frames - 1; ++i) h.step();
  EXPECT_EQ(h.ex.state(), State::follow) << "the count restarts after a far frame";
  h.step();
  EXPECT_EQ(h.ex.state(), State::approach);
  EXPECT_TRUE(h.saw(State::follow, State::approach, Reason::end_detected));
  EXPECT_EQ(h.ex.stats().ends, 1u);
}

TEST(Explorer, ApproachCreepsToTheTurnPointByOdometry) {
  Harness h;
  h.to_follow();
  h.p = Harness::corridor(1.4f);  // the estimate stays at 1.4 m: odometry ends the approach
  ASSERT_TRUE(h.run_until(State::approach, 1.0));
  const double x0 = h.odom.x_m;
  h.run(0.5);
  EXPECT_NEAR(h.cmd.v_mps, h.cfg.approach_speed_mps, 1e-4f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 5.0));
  EXPECT_TRUE(h.saw(State::approach, State::stop_at_end, Reason::at_turn_point));
  EXPECT_NEAR(h.odom.x_m - x0, 1.4 - h.cfg.turn_distance_m, 0.12);
}

// Near the end wall the perceived heading is pulled towards a junction's open side: once the
// snapped odometric frame is aligned the approach holds it instead of turning with the pull.
TEST(Explorer, ApproachSteersOnTheOdometricFrameNotOnAPulledHeading) {
  Harness h;
  h.to_follow();
  h.run(0.5);  // agreeing frames align the snapped frame
  h.p = Harness::corridor(1.4f, 30.0f);  // pulled 30 deg to the right of the axis
  ASSERT_TRUE(h.run_until(State::approach, 1.0));
  double max_dev = 0.0;
  while (h.ex.state() == State::approach) {
    h.step();
    max_dev = std::fmax(max_dev, std::fabs(h.odom.theta_rad));
  }
  EXPECT_TRUE(h.saw(State::approach, State::stop_at_end, Reason::at_turn_point));
  EXPECT_LT(max_dev, 2.0 * kDeg) << "the pulled heading (would be a CCW turn) must not steer";

  Harness g;  // no aligned frame yet (no follow frames past the settle time): the perception steers
  ASSERT_TRUE(g.run_until(State::follow, 2.0));
  g.p = Harness::corridor(1.4f, 20.0f);
  g.run(g.cfg.follow_settle_s + 0.1);
  ASSERT_TRUE(g.run_until(State::approach, 1.0));
  g.step();
  EXPECT_GT(g.cmd.w_radps, 0.0f);
}

TEST(Explorer, ApproachEndsWhenTheEstimateReachesTheTurnPoint) {
  Harness h;
  h.to_follow();
  h.p = Harness::corridor(1.4f);
  ASSERT_TRUE(h.run_until(State::approach, 1.0));
  h.p = Harness::corridor(0.95f);
  h.step();
  EXPECT_EQ(h.ex.state(), State::stop_at_end);
  EXPECT_EQ(h.last()->reason, Reason::at_turn_point);
}

TEST(Explorer, ApproachTimeoutStops) {
  Harness h;
  h.to_follow();
  h.p = Harness::corridor(1.4f);
  ASSERT_TRUE(h.run_until(State::approach, 1.0));
  h.translates = false;
  h.inhibited = true;  // held by the watchdog: no stall, but the approach gives up
  ASSERT_TRUE(h.run_until(State::stop_at_end, 10.0));
  EXPECT_TRUE(h.saw(State::approach, State::stop_at_end, Reason::turn_timeout));
}

TEST(Explorer, NoApproachWhenAlreadyAtTheTurnPoint) {
  ExplorerConfig c;
  c.turn_distance_m = 1.5f;
  Harness h(c);
  h.to_follow();
  h.p = Harness::corridor(1.4f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 1.0));
  EXPECT_TRUE(h.saw(State::follow, State::stop_at_end, Reason::end_detected));
}

TEST(Explorer, FollowIgnoresTheEndWhileSettling) {
  Harness h;
  ASSERT_TRUE(h.run_until(State::follow, 2.0));
  h.p = Harness::corridor(1.0f);
  h.run(h.cfg.follow_settle_s * 0.8);
  EXPECT_EQ(h.ex.state(), State::follow);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 1.0));
}

TEST(Explorer, FollowFacingAWallRecovers) {
  Harness h;
  h.to_follow();
  h.p = Harness::corridor(0.5f);
  ASSERT_TRUE(h.run_until(State::recover, 1.0));
  EXPECT_TRUE(h.saw(State::follow, State::recover, Reason::facing_wall));
  EXPECT_EQ(h.ex.stats().recoveries, 1u);
}

TEST(Explorer, FollowTooCloseToAWallRecovers) {
  Harness h;
  h.to_follow();
  h.p.lateral_valid = true;
  h.p.width_m = 1.8f;
  h.p.lateral_m = 0.5f;  // 0.9 - 0.5 - 0.245 = 0.155 m: fine
  h.run(0.5);
  EXPECT_EQ(h.ex.state(), State::follow);
  EXPECT_TRUE(h.ex.lateral_known());
  for (int k = 0; k < 10 && h.ex.state() == State::follow; ++k) {
    h.p.lateral_m = 0.5f + 0.02f * static_cast<float>(k);  // towards 0.045 m
    h.step();
  }
  h.p.lateral_m = 0.7f;
  h.run(0.5);
  EXPECT_TRUE(h.saw(State::follow, State::recover, Reason::too_close_to_wall));
}

TEST(Explorer, FollowWithoutPerceptionStopsThenRecovers) {
  Harness h;
  h.to_follow();
  h.run(2.0);
  ASSERT_GT(h.cmd.v_mps, 0.3f);
  h.p.valid = false;
  h.run(h.cfg.invalid_stop_s + 0.6);  // braking from 0.4 m/s takes 0.4 s
  EXPECT_EQ(h.ex.state(), State::follow);
  EXPECT_EQ(h.cmd.v_mps, 0.0f) << "no translation without perception";
  h.p.valid = true;
  h.p.heading_valid = false;  // frames but no corridor estimate: same thing
  ASSERT_TRUE(h.run_until(State::recover, h.cfg.invalid_recover_s + 0.5));
  EXPECT_TRUE(h.saw(State::follow, State::recover, Reason::perception_invalid));
}

TEST(Explorer, FollowStallRecoversAndBacksOff) {
  Harness h;
  h.to_follow();
  h.run(1.0);
  h.translates = false;  // wheels spin, robot does not move
  ASSERT_TRUE(h.run_until(State::recover, h.cfg.stall_time_s + 0.5));
  EXPECT_TRUE(h.saw(State::follow, State::recover, Reason::stalled));
  h.translates = true;
  ASSERT_TRUE(h.run_until(State::back_off, 3.0));
  EXPECT_TRUE(h.saw(State::recover, State::back_off, Reason::stalled));
  const double x0 = h.odom.x_m;
  h.run(0.5);
  EXPECT_LT(h.cmd.v_mps, 0.0f);
  EXPECT_LT(h.odom.x_m, x0);
  ASSERT_TRUE(h.run_until(State::scan, 5.0));
  EXPECT_TRUE(h.saw(State::back_off, State::scan, Reason::backed_off));
}

TEST(Explorer, BumperStallRecoversAtOnce) {
  Harness h;
  h.to_follow();
  h.stalled = true;
  h.step();
  EXPECT_EQ(h.ex.state(), State::recover);
  EXPECT_EQ(h.last()->reason, Reason::stalled);
}

TEST(Explorer, InhibitedMotionIsNotAStall) {
  Harness h;
  h.to_follow();
  h.run(1.0);
  h.translates = false;
  h.inhibited = true;  // the watchdog holds the base
  h.run(h.cfg.stall_time_s * 3);
  EXPECT_EQ(h.ex.state(), State::follow);
}

// --- end of corridor: stop, probe, turn --------------------------------------------------

// Drives into an end; the scene decides which sides are open.
void to_end(Harness& h) {
  h.to_follow();
  h.p = Harness::corridor(1.4f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 5.0));
}

void use_scene(Harness& h, Scene s) {
  h.script = [s](Harness& hh) {
    if (hh.ex.state() == State::stop_at_end || hh.ex.state() == State::probe_first ||
        hh.ex.state() == State::probe_second || hh.ex.state() == State::scan ||
        hh.ex.state() == State::turn || hh.ex.state() == State::turn_around) {
      hh.p = Harness::corridor(1.4f);
      hh.p.heading_valid = false;
      hh.p.entropy = s.entropy(hh.odom.theta_rad);
    } else {
      hh.p = Harness::corridor(10.0f);
    }
  };
}

TEST(Explorer, StopThenFirstSideOpenTurnsLeft) {
  Harness h;
  to_end(h);
  use_scene(h, Scene{{kPi / 2}});
  ASSERT_TRUE(h.run_until(State::probe_first, h.cfg.stop_timeout_s + 0.5));
  EXPECT_TRUE(h.saw(State::stop_at_end, State::probe_first, Reason::stopped));
  EXPECT_NEAR(h.ex.wall_entropy(), 3.0f, 1e-4f);
  h.run(0.3);
  EXPECT_GT(h.cmd.w_radps, 0.0f) << "left first: CCW";
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_TRUE(h.saw(State::probe_first, State::follow, Reason::first_side_open));
  EXPECT_NEAR(h.odom.theta_rad, kPi / 2, 4.0 * kDeg);
  EXPECT_NEAR(h.ex.probe_entropy(0), 5.0f, 1e-4f);
  EXPECT_EQ(h.ex.stats().turns, 1u);
}

// At an end stop without room to turn in place the robot reverses straight (at most
// room_back_off_m, or until there is room), stops again, then probes; with room it does not.
TEST(Explorer, EndStopWithoutRoomBacksOffBeforeTheProbe) {
  Harness h;
  to_end(h);
  use_scene(h, Scene{{kPi / 2}});
  h.room = false;
  const double x_stop = h.odom.x_m;
  double x_min = x_stop;
  bool probed = false;
  for (int i = 0; i < 300 && !probed; ++i) {
    h.step();
    x_min = std::fmin(x_min, h.odom.x_m);
    EXPECT_GE(h.cmd.v_mps, -h.cfg.back_off_speed_mps - 1e-6f);
    if (h.ex.state() == State::stop_at_end) {
      EXPECT_EQ(h.cmd.w_radps, 0.0f);  // straight back
    }
    probed = h.ex.state() == State::probe_first;
  }
  ASSERT_TRUE(probed);
  EXPECT_TRUE(h.saw(State::stop_at_end, State::probe_first, Reason::stopped));
  EXPECT_NEAR(x_stop - x_min, static_cast<double>(h.cfg.room_back_off_m), 0.03);
  EXPECT_EQ(h.ex.stats().room_back_offs, 1u);
  // It stopped before turning.
  EXPECT_LT(std::fabs(h.odom.v_mps), h.cfg.stopped_speed_mps + 1e-6f);

  Harness g;  // with room: no back-off
  to_end(g);
  use_scene(g, Scene{{kPi / 2}});
  const double xs = g.odom.x_m;
  ASSERT_TRUE(g.run_until(State::probe_first, g.cfg.stop_timeout_s + 0.5));
  EXPECT_NEAR(g.odom.x_m, xs, 0.05);
  EXPECT_EQ(g.ex.stats().room_back_offs, 0u);

  ExplorerConfig c;  // room regained while reversing: stops reversing at once
  Harness r(c);
  to_end(r);
  use_scene(r, Scene{{kPi / 2}});
  r.room = false;
  const double xr = r.odom.x_m;
  for (int i = 0; i < 300 && r.odom.x_m > xr - 0.1; ++i) r.step();
  r.room = true;
  ASSERT_TRUE(r.run_until(State::probe_first, r.cfg.stop_timeout_s + 1.0));
  EXPECT_GT(r.odom.x_m, xr - 0.2);
}

TEST(Explorer, FirstSideClosedThenSecondSideOpenTurnsRight) {
  Harness h;
  to_end(h);
  use_scene(h, Scene{{-kPi / 2}});
  ASSERT_TRUE(h.run_until(State::probe_second, 12.0));
  EXPECT_TRUE(h.saw(State::probe_first, State::probe_second, Reason::first_side_closed));
  h.run(0.3);
  EXPECT_LT(h.cmd.w_radps, 0.0f) << "from the left side to the right: clockwise";
  ASSERT_TRUE(h.run_until(State::follow, 15.0));
  EXPECT_TRUE(h.saw(State::probe_second, State::follow, Reason::second_side_open));
  EXPECT_NEAR(h.odom.theta_rad, -kPi / 2, 4.0 * kDeg);
}

TEST(Explorer, DeadEndTurnsAround) {
  Harness h;
  to_end(h);
  use_scene(h, Scene{{kPi}});  // only the way back is open
  ASSERT_TRUE(h.run_until(State::turn_around, 20.0));
  EXPECT_TRUE(h.saw(State::probe_second, State::turn_around, Reason::dead_end));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_TRUE(h.saw(State::turn_around, State::follow, Reason::turn_done));
  EXPECT_NEAR(std::fabs(h.odom.theta_rad), kPi, 4.0 * kDeg);
  EXPECT_EQ(h.ex.stats().dead_ends, 1u);
}

TEST(Explorer, LateralCueIsForgottenInANewCorridor) {
  Harness h;
  h.to_follow();
  h.p.lateral_valid = true;
  h.p.lateral_m = 0.2f;
  h.p.width_m = 2.0f;
  h.run(0.5);
  ASSERT_TRUE(h.ex.lateral_known());
  h.p = Harness::corridor(1.4f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 5.0));
  use_scene(h, Scene{{kPi / 2}});
  ASSERT_TRUE(h.run_until(State::follow, 15.0));
  EXPECT_FALSE(h.ex.lateral_known()) << "the old corridor's centre line says nothing about the new one";
}

// --- path blocked (the safety layer's lasting protective stop, issue 10) -----------------

TEST(Explorer, PathBlockedInFollowBacksOffThenProbesTheSidesAndTakesAnOpenOne) {
  Harness h;
  h.to_follow();
  ASSERT_EQ(h.ex.state(), State::follow);
  const Scene scene{{-kPi / 2}};  // an opening on the right; ahead is open but blocked
  h.script = [scene](Harness& hh) {
    hh.p = Harness::corridor(10.0f);
    if (hh.ex.state() != State::follow && hh.ex.state() != State::back_off) {
      hh.p.heading_valid = false;
      hh.p.entropy = scene.entropy(hh.odom.theta_rad);
    }
  };
  const double x0 = h.odom.x_m;
  h.blocked = true;
  h.step();
  EXPECT_EQ(h.ex.state(), State::back_off);
  EXPECT_TRUE(h.saw(State::follow, State::back_off, Reason::path_blocked));
  EXPECT_STREQ(reason_name(Reason::path_blocked), "path_blocked");
  EXPECT_EQ(h.ex.stats().blocked, 1u);
  h.blocked = false;  // the layer lets the robot reverse (its rear is clear)
  ASSERT_TRUE(h.run_until(State::stop_at_end, 10.0));
  EXPECT_TRUE(h.saw(State::back_off, State::stop_at_end, Reason::path_blocked));
  EXPECT_NEAR(x0 - h.odom.x_m, h.cfg.blocked_back_off_m, 0.05) << "backed off to give room";
  ASSERT_TRUE(h.run_until(State::follow, 20.0));
  EXPECT_TRUE(h.saw(State::probe_second, State::follow, Reason::second_side_open));
  EXPECT_NEAR(h.odom.theta_rad, -kPi / 2, 4.0 * kDeg);
}

TEST(Explorer, PathBlockedWithBothSidesWallsTurnsBack) {
  Harness h;
  h.to_follow();
  h.script = [](Harness& hh) {
    hh.p = Harness::corridor(10.0f);
    if (hh.ex.state() != State::follow && hh.ex.state() != State::back_off) {
      hh.p.heading_valid = false;
      hh.p.entropy = 3.0f;  // walls either side (and an obstacle ahead)
    }
  };
  h.blocked = true;
  h.step();
  h.blocked = false;
  ASSERT_TRUE(h.run_until(State::turn_around, 30.0));
  EXPECT_TRUE(h.saw(State::follow, State::back_off, Reason::path_blocked));
  EXPECT_TRUE(h.saw(State::probe_second, State::turn_around, Reason::dead_end));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_NEAR(std::fabs(h.odom.theta_rad), kPi, 4.0 * kDeg);
  EXPECT_EQ(h.ex.stats().blocked, 1u);
}

TEST(Explorer, AReversingRobotBlockedBehindGoesOnWithoutTheBackOff) {
  Harness h;
  h.to_follow();
  use_scene(h, Scene{{}});
  h.blocked = true;
  h.translates = false;  // neither forward nor back
  h.step();
  ASSERT_EQ(h.ex.state(), State::back_off);
  ASSERT_TRUE(h.run_until(State::stop_at_end, h.cfg.blocked_retry_s + 0.5));
  EXPECT_TRUE(h.saw(State::back_off, State::stop_at_end, Reason::path_blocked));
  EXPECT_EQ(h.ex.stats().blocked, 2u);
}

TEST(Explorer, ABlockedRotationBacksOffAndScansAgain) {
  Harness h;
  to_end(h);
  use_scene(h, Scene{{kPi / 2}});
  ASSERT_TRUE(h.run_until(State::probe_first, h.cfg.stop_timeout_s + 0.5));
  h.blocked = true;  // the turn's sweep is blocked (a person beside the robot)
  h.step();
  EXPECT_EQ(h.ex.state(), State::back_off);
  EXPECT_TRUE(h.saw(State::probe_first, State::back_off, Reason::path_blocked));
  EXPECT_EQ(h.ex.stats().blocked, 1u);
  h.blocked = false;
  ASSERT_TRUE(h.run_until(State::scan, 10.0));
  EXPECT_TRUE(h.saw(State::back_off, State::scan, Reason::backed_off));
}

TEST(Explorer, ABlockedPlaceIsNotDrivenIntoAgainWhileRemembered) {
  Harness h;
  h.to_follow();
  use_scene(h, Scene{{}});  // walls either side everywhere: blocked ahead means turning back
  h.blocked = true;
  h.step();
  h.blocked = false;
  ASSERT_TRUE(h.run_until(State::turn_around, 30.0));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));  // heading back, away from the blocked place
  h.run(2.0);
  // An end behind: turn back towards the blocked place (which the layer no longer reports).
  h.script = nullptr;
  h.p = Harness::corridor(1.4f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 5.0));
  use_scene(h, Scene{{}});
  ASSERT_TRUE(h.run_until(State::turn_around, 30.0));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_NEAR(std::fabs(h.odom.theta_rad), 0.0, 5.0 * kDeg);
  const size_t before = h.log.size();
  ASSERT_TRUE(h.run_until(State::back_off, 20.0)) << "reacts before the layer has to stop it";
  EXPECT_EQ(h.log.back().reason, Reason::path_blocked);
  EXPECT_GT(h.log.size(), before);
  EXPECT_EQ(h.ex.stats().blocked, 2u);
}

TEST(Explorer, ABlockedPlaceIsForgottenAfterTheMemory) {
  ExplorerConfig c;
  c.blocked_memory_s = 1.0f;
  Harness h(c);
  h.to_follow();
  use_scene(h, Scene{{}});
  h.blocked = true;
  h.step();
  h.blocked = false;
  ASSERT_TRUE(h.run_until(State::turn_around, 30.0));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  h.run(2.0);
  h.script = nullptr;
  h.p = Harness::corridor(1.4f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 5.0));
  use_scene(h, Scene{{}});
  ASSERT_TRUE(h.run_until(State::turn_around, 30.0));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  h.run(8.0);  // past the place
  EXPECT_EQ(h.ex.stats().blocked, 1u);
}

TEST(Explorer, ProbeOrderAlternatesBetweenEnds) {
  Harness h;
  to_end(h);
  use_scene(h, Scene{{kPi / 2, -kPi / 2}});  // T: both open
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_NEAR(h.odom.theta_rad, kPi / 2, 4.0 * kDeg);  // first end: left
  h.script = nullptr;
  h.run(h.cfg.follow_settle_s + 0.1);
  h.p = Harness::corridor(1.4f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, 5.0));
  use_scene(h, Scene{{kPi, 0.0}});  // both sides open again (world turned with the robot)
  ASSERT_TRUE(h.run_until(State::probe_first, 3.0));
  h.run(0.3);
  EXPECT_LT(h.cmd.w_radps, 0.0f) << "second end: right first";
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_NEAR(h.odom.theta_rad, 0.0, 4.0 * kDeg);
}

// Branch memory at ends: three end stops at one place (each 0.4-0.6 m on from the last, every
// side open). The alternation (right first here) would turn right at the third stop, into the
// exit already taken at the first; the memory probes the never-taken left side first.
struct EndTurns {
  std::vector<float> first_w;  // sign of the first probe's rotation at each stop (> 0: left)
  ExplorerStats stats;
};
EndTurns three_stops_at_one_place(bool memory) {
  ExplorerConfig c;
  c.probe_left_first = false;
  c.branch_memory = memory;
  Harness h(c);
  h.script = [](Harness& hh) {
    const State s = hh.ex.state();
    hh.p = Harness::corridor(s == State::startup ? 10.0f : 1.4f);
    if (s == State::probe_first || s == State::probe_second) {
      hh.p.heading_valid = false;
      hh.p.entropy = 5.0f;  // every side open
    } else if (s == State::stop_at_end || s == State::turn || s == State::turn_around) {
      hh.p.heading_valid = false;
      hh.p.entropy = 3.0f;  // the end wall
    }
  };
  EndTurns r;
  EXPECT_TRUE(h.run_until(State::follow, 2.0));
  for (int stop = 0; stop < 3; ++stop) {
    EXPECT_TRUE(h.run_until(State::probe_first, 15.0)) << "stop " << stop;
    h.run(0.3);
    r.first_w.push_back(h.cmd.w_radps);
    EXPECT_TRUE(h.run_until(State::follow, 10.0)) << "stop " << stop;
  }
  r.stats = h.ex.stats();
  return r;
}

TEST(Explorer, BranchMemoryProbesTheExitNotTakenFirstAtAKnownEnd) {
  const EndTurns mem = three_stops_at_one_place(true);
  ASSERT_EQ(mem.first_w.size(), 3u);
  EXPECT_LT(mem.first_w[0], 0.0f) << "first stop: right (the alternation)";
  EXPECT_GT(mem.first_w[1], 0.0f) << "second stop: left (the alternation; no memory of these exits)";
  EXPECT_GT(mem.first_w[2], 0.0f) << "third stop: left, not the right exit taken at the first";
  EXPECT_EQ(mem.stats.branch_revisits, 2u);
  EXPECT_EQ(mem.stats.branch_reordered, 1u);
  EXPECT_EQ(mem.stats.turns, 3u);

  const EndTurns alt = three_stops_at_one_place(false);
  ASSERT_EQ(alt.first_w.size(), 3u);
  EXPECT_LT(alt.first_w[2], 0.0f) << "without the memory: the alternation, right";
  EXPECT_EQ(alt.stats.branch_revisits, 0u);
  EXPECT_EQ(alt.stats.branch_reordered, 0u);
}

// The end stop's probes are recorded at its place (walls, openings, the exit taken), and
// stops within the radius are that place; at stop 2 the remembered wall is a candidate again
// and is probed last (here the alternation agrees; BranchMemory.AKnownWallComesLast... has
// the order on its own).
TEST(Explorer, BranchMemoryRecordsTheProbesAndExitsOfAnEnd) {
  ExplorerConfig c;
  c.probe_left_first = false;  // alternation: right, left, right
  Harness h(c);
  int stop = 0;
  h.script = [&stop](Harness& hh) {
    const State s = hh.ex.state();
    hh.p = Harness::corridor(s == State::startup ? 10.0f : 1.4f);
    if (s == State::probe_first || s == State::probe_second) {
      hh.p.heading_valid = false;
      // Stop 0 faces +x: right (-y) a wall, left (+y) open. Then the robot faces +y; at
      // stop 1 left is -x and right +x; the memory knows -y is a wall (not a candidate).
      const double th = hh.odom.theta_rad;
      hh.p.entropy = std::fabs(wrap_pi(th + kPi / 2)) < 30.0 * kDeg ? 3.0f : 5.0f;
    } else if (s == State::stop_at_end || s == State::turn || s == State::turn_around) {
      hh.p.heading_valid = false;
      hh.p.entropy = 3.0f;
    }
  };
  ASSERT_TRUE(h.run_until(State::follow, 2.0));
  ASSERT_TRUE(h.run_until(State::probe_first, 15.0));
  h.run(0.3);
  EXPECT_LT(h.cmd.w_radps, 0.0f) << "stop 0: right first";
  ASSERT_TRUE(h.run_until(State::follow, 15.0));
  EXPECT_TRUE(h.saw(State::probe_second, State::follow, Reason::second_side_open));
  EXPECT_NEAR(h.odom.theta_rad, kPi / 2, 5.0 * kDeg);
  const lrnav::explore::BranchMemory& m = h.ex.branch_memory();
  ASSERT_EQ(m.size(), 1);
  EXPECT_NE(m.place(0).closed & (1u << 3), 0u) << "-y is a wall";
  EXPECT_NE(m.place(0).open & (1u << 1), 0u) << "+y is open";
  EXPECT_EQ(m.place(0).taken[1], 1u);
  ++stop;
  ASSERT_TRUE(h.run_until(State::probe_first, 15.0));
  h.run(0.3);
  EXPECT_GT(h.cmd.w_radps, 0.0f) << "stop 1 (facing +y): left first, the alternation (no wall among -x/+x)";
  ASSERT_TRUE(h.run_until(State::follow, 15.0));
  EXPECT_NEAR(std::fabs(h.odom.theta_rad), kPi, 5.0 * kDeg);  // took -x
  // Stop 2 faces -x: left is -y (the wall), right +y (taken once): +y first, and it is open.
  ASSERT_TRUE(h.run_until(State::probe_first, 15.0));
  h.run(0.3);
  EXPECT_LT(h.cmd.w_radps, 0.0f) << "stop 2 (facing -x): right (+y) first, the wall (-y) last";
  ASSERT_TRUE(h.run_until(State::follow, 15.0));
  EXPECT_TRUE(h.saw(State::probe_first, State::follow, Reason::first_side_open));
  EXPECT_EQ(m.size(), 1) << "every stop was at the one place";
}

TEST(Explorer, OpenSideNeedsMoreEntropyThanTheWall) {
  Harness h;
  to_end(h);
  Scene s{{kPi / 2}};
  s.h_open = 3.1f;  // barely above the end wall: not open
  use_scene(h, s);
  ASSERT_TRUE(h.run_until(State::turn_around, 20.0));
}

TEST(Explorer, TurnTimeoutRecovers) {
  Harness h;
  to_end(h);
  use_scene(h, Scene{{kPi / 2}});
  h.rotates = false;  // the base does not turn
  ASSERT_TRUE(h.run_until(State::recover, h.cfg.stop_timeout_s + h.cfg.turn_timeout_s + 1.0));
  EXPECT_TRUE(h.saw(State::probe_first, State::recover, Reason::turn_timeout));
}

TEST(Explorer, RecoveryAfterATurnTimeoutBacksOffBeforeScanning) {
  // A turn that times out was held (next to a wall): scanning on the spot would time out
  // again, so the robot reverses first.
  Harness h;
  to_end(h);
  use_scene(h, Scene{{kPi / 2}});
  h.rotates = false;
  ASSERT_TRUE(h.run_until(State::recover, h.cfg.stop_timeout_s + h.cfg.turn_timeout_s + 1.0));
  h.rotates = true;
  ASSERT_TRUE(h.run_until(State::back_off, 3.0));
  EXPECT_TRUE(h.saw(State::recover, State::back_off, Reason::turn_blocked));
  EXPECT_STREQ(reason_name(Reason::turn_blocked), "turn_blocked");
  h.run(0.5);
  EXPECT_LT(h.cmd.v_mps, 0.0f);
  ASSERT_TRUE(h.run_until(State::scan, 5.0));
  EXPECT_TRUE(h.saw(State::back_off, State::scan, Reason::backed_off));
}

TEST(Explorer, TurnAroundTimeoutRecovers) {
  Harness h;
  to_end(h);
  use_scene(h, Scene{{kPi}});
  ASSERT_TRUE(h.run_until(State::turn_around, 20.0));
  h.rotates = false;
  ASSERT_TRUE(h.run_until(State::recover, h.cfg.turn_timeout_s + 1.0));
  EXPECT_TRUE(h.saw(State::turn_around, State::recover, Reason::turn_timeout));
}

// --- side probes in the middle of a corridor ------------------------------------------------

// A corridor along +x (theta 0) with an opening to the left for x in [3, 5].
void opening_scene(Harness& h) {
  h.script = [](Harness& hh) {
    hh.p = Harness::corridor(20.0f);
    const double th = hh.odom.theta_rad;
    if (std::fabs(wrap_pi(th)) < 30.0 * kDeg) return;  // along the corridor: high entropy
    hh.p.heading_valid = false;
    const bool left = std::fabs(wrap_pi(th - kPi / 2)) < 20.0 * kDeg;
    const bool in_opening = hh.odom.x_m > 3.0 && hh.odom.x_m < 5.0;
    hh.p.entropy = (left && in_opening) ? 5.1f : 3.0f;
    if (left && in_opening && hh.ex.state() == State::follow) {
      hh.p = Harness::corridor(20.0f);  // into the side corridor
    }
  };
}

// The scene's opening (x 3..5) is sized for probes every metre.
ExplorerConfig probe_every_metre() {
  ExplorerConfig c;
  c.side_probe_interval_m = 1.0f;
  return c;
}

TEST(Explorer, SideProbeStopsProbesBothSidesAndGoesStraightAtWalls) {
  Harness h(probe_every_metre());
  opening_scene(h);
  h.to_follow();
  ASSERT_TRUE(h.run_until(State::side_stop, 5.0));
  EXPECT_TRUE(h.saw(State::follow, State::side_stop, Reason::probe_point));
  ASSERT_TRUE(h.run_until(State::probe_second, 10.0));
  EXPECT_TRUE(h.saw(State::probe_first, State::probe_second, Reason::first_side_closed));
  ASSERT_TRUE(h.run_until(State::turn, 10.0));
  EXPECT_TRUE(h.saw(State::probe_second, State::turn, Reason::go_straight));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_TRUE(h.saw(State::turn, State::follow, Reason::go_straight));
  EXPECT_NEAR(h.odom.theta_rad, 0.0, 5.0 * kDeg);
  EXPECT_GE(h.ex.stats().side_probes, 1u);
}

// Too near a wall to turn in place (SafetyLayer::room_to_rotate): the probe point is passed
// on, the robot keeps following, and it probes as soon as there is room.
TEST(Explorer, SideProbeWaitsForRoomToTurn) {
  Harness h(probe_every_metre());  // the scripted opening is sized for 1 m probe points
  opening_scene(h);
  h.to_follow();
  h.room = false;
  for (int i = 0; i < 300; ++i) {  // 10 s: several probe intervals at full speed
    h.step();
    ASSERT_NE(h.ex.state(), State::side_stop) << "probed without room at x = " << h.odom.x_m;
  }
  EXPECT_EQ(h.ex.state(), State::follow);
  EXPECT_GT(h.odom.x_m, 2.0 * static_cast<double>(h.cfg.side_probe_interval_m));
  EXPECT_EQ(h.ex.stats().side_probes, 0u);
  EXPECT_EQ(h.ex.stats().probes_deferred, 1u);  // one deferred probe point, counted once
  h.room = true;
  ASSERT_TRUE(h.run_until(State::side_stop, 0.2));  // the next tick with room
  EXPECT_TRUE(h.saw(State::follow, State::side_stop, Reason::probe_point));
  EXPECT_EQ(h.ex.stats().side_probes, 1u);
}

TEST(Explorer, SideProbeTakesAnOpeningAtItsCentreOrGoesOn) {
  int turned = 0, straight = 0;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    ExplorerConfig c = probe_every_metre();
    c.seed = seed;
    Harness h(c);
    opening_scene(h);
    h.to_follow();
    // Drive until the robot has passed the opening or turned into it.
    for (int i = 0; i < 3000 && h.odom.x_m < 6.0 && h.ex.stats().side_turns == 0; ++i) h.step();
    if (h.ex.stats().side_turns == 0) {
      ++straight;
      EXPECT_EQ(h.ex.state(), State::follow);
      continue;
    }
    ++turned;
    EXPECT_TRUE(h.saw(State::probe_second, State::side_advance, Reason::first_side_open) ||
                h.saw(State::probe_second, State::side_advance, Reason::second_side_open));
    ASSERT_TRUE(h.run_until(State::turn, 60.0));  // the edge search probes every 0.4 m
    EXPECT_TRUE(h.saw(State::side_advance, State::turn, Reason::at_opening_centre));
    ASSERT_TRUE(h.run_until(State::follow, 10.0));
    EXPECT_NEAR(h.odom.theta_rad, kPi / 2, 6.0 * kDeg);
    // Near the opening's centre (x = 4): the edges are known to half an interval / half a step.
    EXPECT_NEAR(h.odom.x_m, 4.0, 0.45);
  }
  EXPECT_GT(turned, 0);
  EXPECT_GT(straight, 0);
}

TEST(Explorer, OpeningCueSchedulesASideProbeAhead) {
  // Regular probes far apart: only the cue can place this one.
  ExplorerConfig c;
  c.side_probe_interval_m = 50.0f;
  Harness h(c);
  h.p = Harness::corridor(30.0f);
  h.to_follow();
  h.run(3.0);  // settled, the snapped frame aligned
  // The heading is pulled 20 deg towards an opening for a second, odometry says straight.
  h.p = Harness::corridor(30.0f, -20.0f);
  const int n = c.side_cue_frames;
  for (int i = 0; i < n + 20; ++i) h.step();
  EXPECT_NEAR(h.cmd.w_radps, 0.0f, 0.02f) << "the pull must not steer";
  const double x_cue = h.odom.x_m;
  h.script = [](Harness& hh) {  // walls both sides: low entropy facing away from the axis
    hh.p = Harness::corridor(30.0f);
    if (std::fabs(wrap_pi(hh.odom.theta_rad)) < 30.0 * kDeg) return;
    hh.p.heading_valid = false;
    hh.p.entropy = 3.0f;
  };
  ASSERT_TRUE(h.run_until(State::side_stop, 20.0));
  EXPECT_TRUE(h.saw(State::follow, State::side_stop, Reason::opening_cue));
  EXPECT_STREQ(reason_name(Reason::opening_cue), "opening_cue");
  EXPECT_EQ(h.ex.stats().cue_probes, 1u);
  // The probe is about side_cue_ahead_m past the cue's onset (n frames before x_cue).
  EXPECT_NEAR(h.odom.x_m - x_cue, c.side_cue_ahead_m, 0.5);
  ASSERT_TRUE(h.run_until(State::follow, 20.0));
  EXPECT_TRUE(h.saw(State::turn, State::follow, Reason::go_straight));
  // A short pull (fewer frames than side_cue_frames) schedules nothing.
  h.run(4.0);
  h.script = nullptr;
  h.p = Harness::corridor(30.0f, -20.0f);
  for (int i = 0; i < n - 2; ++i) h.step();
  h.p = Harness::corridor(30.0f);
  h.run(15.0);
  EXPECT_EQ(h.ex.stats().cue_probes, 1u);
  // Off with side probes off.
  ExplorerConfig off;
  off.side_probe_interval_m = 0.0f;
  Harness h2(off);
  h2.p = Harness::corridor(30.0f);
  h2.to_follow();
  h2.run(3.0);
  h2.p = Harness::corridor(30.0f, -20.0f);
  for (int i = 0; i < n + 20; ++i) h2.step();
  h2.p = Harness::corridor(30.0f);
  h2.run(10.0);
  EXPECT_EQ(h2.ex.stats().side_probes, 0u);
}

// The layer stops the edge search of a side advance at the end wall it sees: the search ends
// there at once (no wait for path_blocked, no back-off), the robot drives back to the centre of
// what it found open and turns into the opening.
TEST(Explorer, AStopAtTheSeenWallEndsTheSideAdvanceAtOnce) {
  bool done = false;
  for (uint32_t seed = 1; seed <= 8 && !done; ++seed) {
    ExplorerConfig c;
    c.seed = seed;
    Harness h(c);
    opening_scene(h);
    h.to_follow();
    for (int i = 0; i < 3000 && h.odom.x_m < 6.0 && h.ex.state() != State::side_advance; ++i) h.step();
    if (h.ex.state() != State::side_advance) continue;  // this seed went straight on
    // Creeping along the axis (the edge search's first step).
    for (int i = 0; i < 600 && !(h.ex.state() == State::side_advance && h.cmd.v_mps > 0.05f); ++i) h.step();
    ASSERT_EQ(h.ex.state(), State::side_advance);
    ASSERT_GT(h.cmd.v_mps, 0.05f);
    done = true;
    const auto scene = h.script;
    h.script = [scene](Harness& hh) {
      scene(hh);
      if (std::fabs(wrap_pi(hh.odom.theta_rad)) < 30.0 * kDeg) hh.p.distance_m = 0.5f;  // the end wall
    };
    const double x_stop = h.odom.x_m;
    h.translates = false;
    h.stopped = true;  // the layer stops the robot at that wall
    h.step();
    EXPECT_EQ(h.ex.stats().blocked, 1u) << "reacts at once";
    h.run(0.5);
    h.stopped = false;
    h.translates = true;
    ASSERT_TRUE(h.run_until(State::turn, 20.0));
    EXPECT_TRUE(h.saw(State::side_advance, State::turn, Reason::at_opening_centre));
    EXPECT_FALSE(h.saw(State::side_advance, State::back_off, Reason::path_blocked));
    EXPECT_LT(h.odom.x_m, x_stop) << "back towards the centre of the open part";
    ASSERT_TRUE(h.run_until(State::follow, 10.0));
    EXPECT_NEAR(h.odom.theta_rad, kPi / 2, 6.0 * kDeg);
    EXPECT_EQ(h.ex.stats().blocked, 1u);
  }
  EXPECT_TRUE(done) << "no seed took the opening";
}

// A stop with the end seen far away may be a person: the explorer waits for path_blocked.
TEST(Explorer, AStopWithTheEndFarAwayWaitsForTheLayer) {
  Harness h;
  h.to_follow();
  h.stopped = true;
  h.translates = false;
  h.inhibited = true;
  h.run(5.0);
  EXPECT_EQ(h.ex.state(), State::follow);
  EXPECT_EQ(h.ex.stats().blocked, 0u);
  h.blocked = true;
  h.step();
  EXPECT_EQ(h.ex.state(), State::back_off);
  EXPECT_EQ(h.ex.stats().blocked, 1u);
}

// A stop while following with the end wall seen within blocked_seen_wall_m: that wall.
TEST(Explorer, AStopAtTheSeenWallWhileFollowingIsAnEndAtOnce) {
  ExplorerConfig c;
  c.stop_distance_m = 0.5f;  // the explorer's own end detection would stop later than the layer
  c.turn_distance_m = 0.4f;
  c.too_close_m = 0.3f;
  Harness h(c);
  h.to_follow();
  h.p = Harness::corridor(0.8f);
  h.stopped = true;
  h.translates = false;
  h.inhibited = true;
  h.step();
  EXPECT_EQ(h.ex.state(), State::back_off);
  EXPECT_EQ(h.ex.stats().blocked, 1u);
}

// --- recovery: scan for the corridor --------------------------------------------------------

TEST(Explorer, RecoveryScansAFullTurnAndHeadsForTheHighestEntropy) {
  Harness h;
  h.p = Harness::corridor(0.5f);  // start facing a wall
  ASSERT_TRUE(h.run_until(State::recover, 1.0));
  const double open = -100.0 * kDeg;  // the corridor is 100 deg to the right
  h.script = [open](Harness& hh) {
    hh.p = Harness::corridor(0.5f);
    hh.p.entropy = std::fabs(wrap_pi(hh.odom.theta_rad - open)) < 15.0 * kDeg ? 5.0f : 2.5f;
    if (hh.ex.state() == State::follow) hh.p = Harness::corridor(10.0f);
  };
  ASSERT_TRUE(h.run_until(State::scan, 3.0));
  EXPECT_TRUE(h.saw(State::recover, State::scan, Reason::recovered_stop));
  h.run(0.5);
  EXPECT_LT(h.cmd.w_radps, 0.0f) << "the scan turns clockwise";
  ASSERT_TRUE(h.run_until(State::turn, 360.0 / h.cfg.scan_turn_dps + 5.0));
  EXPECT_TRUE(h.saw(State::scan, State::turn, Reason::scan_best_entropy));
  ASSERT_EQ(h.ex.scan_bins(), 120);
  EXPECT_NEAR(h.ex.scan_entropy(100 / 3), 5.0f, 1e-3f);
  EXPECT_NEAR(h.ex.scan_entropy(0), 2.5f, 1e-3f);
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_TRUE(h.saw(State::turn, State::follow, Reason::turn_done));
  EXPECT_NEAR(h.odom.theta_rad, open, 6.0 * kDeg);
}

TEST(Explorer, ScanWithoutAnyValidFrameRecoversAgain) {
  Harness h;
  h.p = Harness::corridor(0.5f);
  ASSERT_TRUE(h.run_until(State::recover, 1.0));
  ASSERT_TRUE(h.run_until(State::scan, 3.0));
  h.p.valid = false;
  ASSERT_TRUE(h.run_until(State::recover, 20.0));
  EXPECT_TRUE(h.saw(State::scan, State::recover, Reason::perception_invalid));
}

TEST(Explorer, ScanTimeoutRecovers) {
  Harness h;
  h.p = Harness::corridor(0.5f);
  ASSERT_TRUE(h.run_until(State::scan, 3.0));
  h.rotates = false;
  ASSERT_TRUE(h.run_until(State::recover, h.cfg.scan_timeout_s + 1.0));
  EXPECT_TRUE(h.saw(State::scan, State::recover, Reason::turn_timeout));
}

// --- junction scans with and without a classifier ----------------------------------------

bool fake_classifier(void* ctx, const float* entropy, int n, float step_deg, std::array<float, 4>& open,
                     int& n_open) {
  auto* calls = static_cast<int*>(ctx);
  ++*calls;
  EXPECT_EQ(n, 120);
  EXPECT_FLOAT_EQ(step_deg, 3.0f);
  // Open where the entropy is high, as angles clockwise from the first frame.
  n_open = 0;
  for (int i = 0; i < n && n_open < 4; ++i) {
    if (entropy[i] > 4.0f && (i == 0 || entropy[i - 1] <= 4.0f)) open[static_cast<size_t>(n_open++)] = static_cast<float>(i) * step_deg + 18.0f;
  }
  return true;
}

TEST(Explorer, JunctionScanUsesTheClassifier) {
  ExplorerConfig c;
  c.scan_at_junction = true;
  int calls = 0;
  c.classify = fake_classifier;
  c.classify_ctx = &calls;
  Harness h(c);
  to_end(h);
  use_scene(h, Scene{{kPi, -kPi / 2}});  // back and right open (an L to the right)
  ASSERT_TRUE(h.run_until(State::scan, 3.0));
  EXPECT_TRUE(h.saw(State::stop_at_end, State::scan, Reason::stopped));
  ASSERT_TRUE(h.run_until(State::turn, 20.0));
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(h.saw(State::scan, State::turn, Reason::scan_classified));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_NEAR(h.odom.theta_rad, -kPi / 2, 6.0 * kDeg);
}

TEST(Explorer, JunctionScanWithoutClassifierComparesSides) {
  ExplorerConfig c;
  c.scan_at_junction = true;
  Harness h(c);
  to_end(h);
  use_scene(h, Scene{{kPi, kPi / 2}});
  ASSERT_TRUE(h.run_until(State::turn, 20.0));
  EXPECT_TRUE(h.saw(State::scan, State::turn, Reason::scan_best_entropy));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_NEAR(h.odom.theta_rad, kPi / 2, 6.0 * kDeg);
}

TEST(Explorer, JunctionScanDeadEnd) {
  ExplorerConfig c;
  c.scan_at_junction = true;
  Harness h(c);
  to_end(h);
  use_scene(h, Scene{{kPi}});
  ASSERT_TRUE(h.run_until(State::turn_around, 20.0));
  EXPECT_TRUE(h.saw(State::scan, State::turn_around, Reason::dead_end));
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_NEAR(std::fabs(h.odom.theta_rad), kPi, 6.0 * kDeg);
}

// --- bookkeeping -------------------------------------------------------------------------

TEST(Explorer, TransitionRingDropsTheOldestWhenNotDrained) {
  Explorer ex;
  ExplorerConfig c;
  c.startup_valid_frames = 1;
  c.follow_settle_s = 0.0f;
  c.end_confirm_frames = 1;
  ASSERT_TRUE(ex.init(c).ok());
  Input in;
  in.percept = Harness::corridor(10.0f);
  // follow <-> recover (facing wall) <-> scan ... flip the distance to force transitions.
  int64_t t = 0;
  for (int i = 0; i < 400; ++i) {
    in.t_us = t += 33333;
    in.percept.distance_m = (i % 2 == 0) ? 10.0f : 0.3f;
    ex.step(in);
  }
  EXPECT_LE(ex.pending_transitions(), kTransitionRing);
  if (ex.stats().transitions > static_cast<uint32_t>(kTransitionRing)) {
    EXPECT_EQ(ex.stats().dropped_transitions, ex.stats().transitions - kTransitionRing);
  }
  Transition tr;
  int n = 0;
  while (ex.pop_transition(tr)) ++n;
  EXPECT_EQ(n, std::min<int>(static_cast<int>(ex.stats().transitions), kTransitionRing));
  EXPECT_FALSE(ex.pop_transition(tr));
}

TEST(Explorer, ValidateNamesTheBadField) {
  ExplorerConfig c;
  const char* why = nullptr;
  EXPECT_TRUE(validate(c, &why).ok());
  c.max_speed_mps = -1.0f;
  EXPECT_FALSE(validate(c, &why).ok());
  EXPECT_STREQ(why, "max_speed_mps must be 0.01..2");
  c = {};
  c.too_close_m = 2.0f;  // larger than the stop distance
  EXPECT_FALSE(validate(c, &why).ok());
  EXPECT_STREQ(why, "too_close_m must be 0..stop_distance_m");
  c = {};
  c.open_ahead_frames = 0;
  EXPECT_FALSE(validate(c, &why).ok());
  EXPECT_STREQ(why, "open_ahead_frames must be 1..32");
  c = {};
  c.open_ahead_drop_bits = -0.1f;
  EXPECT_FALSE(validate(c, &why).ok());
  EXPECT_STREQ(why, "open_ahead_drop_bits must be 0..8");
  c = {};
  c.pull_anchor_max_deg = 30.0f;  // beyond pull_max_deg
  EXPECT_FALSE(validate(c, &why).ok());
  EXPECT_STREQ(why, "pull_anchor_max_deg must be 0.5..pull_max_deg");
  c = {};
  c.align_back_off_m = -0.1f;
  EXPECT_FALSE(validate(c, &why).ok());
  EXPECT_STREQ(why, "align_back_off_m must be 0..2");
  c = {};
  c.scan_step_deg = NAN;
  EXPECT_FALSE(validate(c, &why).ok());
  Explorer ex;
  EXPECT_EQ(ex.init(c).code, lrnav::Errc::invalid_argument);
}

TEST(Explorer, WrapPi) {
  EXPECT_NEAR(wrap_pi(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_pi(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_pi(0.1), 0.1, 1e-12);
  EXPECT_EQ(wrap_pi(NAN), 0.0);
}

}  // namespace

// --- false ends: the entropy ahead against a short distance (open_ahead_*) ----------------

namespace lrnav_false_end {
// The harness's corridor percept with an explicit entropy.
Percept seen(float dist, float entropy) {
  Percept q = Harness::corridor(dist);
  q.entropy = entropy;
  return q;
}
}  // namespace lrnav_false_end

TEST(Explorer, FollowDrivesOnPastAShortDistanceWithTheCorridorsEntropyAhead) {
  using lrnav_false_end::seen;
  ExplorerConfig c;
  c.side_probe_interval_m = 0.0f;
  c.open_ahead_drop_bits = 0.30f;  // off by default
  Harness h(c);
  h.to_follow();
  h.run(1.0);  // corridor frames (10 m, 5.2 bits): the reference
  h.p = seen(1.2f, 5.15f);  // a short distance, but the frame still looks down the corridor
  h.run(2.0);
  EXPECT_EQ(h.ex.state(), State::follow);
  EXPECT_TRUE(h.ex.ahead_open());
  EXPECT_GE(h.ex.stats().false_ends, 1u);
  EXPECT_EQ(h.ex.stats().ends, 0u);
  EXPECT_NEAR(h.cmd.v_mps, h.cfg.max_speed_mps, 1e-3f) << "no slow-down for a false end";
  h.p = seen(1.2f, 3.4f);  // the entropy drops: a wall ahead
  ASSERT_TRUE(h.run_until(State::approach, 1.0));
  EXPECT_TRUE(h.saw(State::follow, State::approach, Reason::end_detected));
  EXPECT_FALSE(h.ex.ahead_open());
}

TEST(Explorer, StopFindsTheWayAheadOpenAndFollowsOn) {
  using lrnav_false_end::seen;
  ExplorerConfig c;
  c.side_probe_interval_m = 0.0f;
  c.open_ahead_drop_bits = 0.30f;  // off by default
  Harness h(c);
  h.to_follow();
  h.run(1.0);
  h.p = seen(1.4f, 3.4f);  // looks like an end while driving ...
  ASSERT_TRUE(h.run_until(State::stop_at_end, 5.0));
  EXPECT_EQ(h.ex.stats().ends, 1u);
  h.p = seen(1.4f, 5.1f);  // ... but stopped, the frame ahead is the corridor's
  ASSERT_TRUE(h.run_until(State::follow, h.cfg.stop_timeout_s + 0.5));
  EXPECT_TRUE(h.saw(State::stop_at_end, State::follow, Reason::way_ahead_open));
  EXPECT_STREQ(reason_name(Reason::way_ahead_open), "way_ahead_open");
  EXPECT_EQ(h.ex.stats().ends, 0u);
  EXPECT_EQ(h.ex.stats().false_ends, 1u);
  EXPECT_NEAR(h.ex.wall_entropy(), 0.0f, 1e-6f) << "an open view is no wall reference";
  // For false_end_skip_m no end is taken, whatever the distance (short of facing a wall).
  h.p = seen(1.4f, 3.4f);
  h.run(0.9 * h.cfg.false_end_skip_m / (0.5 * h.cfg.max_speed_mps));
  EXPECT_EQ(h.ex.state(), State::follow);
  ASSERT_TRUE(h.run_until(State::approach, 5.0));
  EXPECT_TRUE(h.saw(State::follow, State::approach, Reason::end_detected));
}

TEST(Explorer, FacingWallRecoveryNeedsAFrameThatLooksLikeAWall) {
  using lrnav_false_end::seen;
  ExplorerConfig c;
  c.side_probe_interval_m = 0.0f;
  c.open_ahead_drop_bits = 0.30f;  // off by default
  Harness h(c);
  to_end(h);
  use_scene(h, Scene{{kPi}});  // a dead end: the end wall's entropy (3.0) is learned
  ASSERT_TRUE(h.run_until(State::follow, 25.0));
  ASSERT_TRUE(h.saw(State::probe_second, State::turn_around, Reason::dead_end));
  EXPECT_NEAR(h.ex.wall_entropy(), 3.0f, 1e-3f);
  // The new leg starts with a garbage distance of 0.5 m but a corridor-like frame (no
  // open-ahead reference in this corridor: every distance is short).
  h.script = [](Harness& hh) { hh.p = seen(0.5f, 5.0f); };
  h.run(h.cfg.follow_settle_s + 1.0);
  EXPECT_EQ(h.ex.state(), State::follow) << "5.0 bits is no wall 0.5 m ahead";
  EXPECT_FALSE(h.ex.ahead_open());
  h.script = [](Harness& hh) { hh.p = seen(0.5f, 3.1f); };
  ASSERT_TRUE(h.run_until(State::recover, 1.0));
  EXPECT_TRUE(h.saw(State::follow, State::recover, Reason::facing_wall));
}

// --- the sonar wall guard (ExplorerConfig::sonar_guard_m, path_free) ----------------------

namespace {

// The sonars' free distance along a command: ahead (v > 0), behind (v < 0), the sweep of a
// rotation in place (v == 0).
std::function<float(float, float)> free_along(float ahead, float behind, float rotation = 2.0f) {
  return [=](float v, float) { return v > 0.0f ? ahead : (v < 0.0f ? behind : rotation); };
}

// Following at speed along the axis with the hook installed and saying nothing (-1).
void follow_with_hook(Harness& h) {
  h.to_follow();
  h.run(1.0);
  ASSERT_EQ(h.ex.state(), State::follow);
  ASSERT_GT(h.cmd.v_mps, 0.1f);
}

TEST(ExplorerWallGuard, AlignedWithTheAxisTheWallAheadIsTheCorridorsEnd) {
  Harness h({}, true);
  follow_with_hook(h);
  const uint32_t ends = h.ex.stats().ends;
  h.free_fn = free_along(0.3f, 2.0f);  // the sonars see the path closed 0.3 m ahead
  h.step();
  EXPECT_EQ(h.ex.state(), State::stop_at_end);
  ASSERT_NE(h.last(), nullptr);
  EXPECT_EQ(h.last()->from, State::follow);
  EXPECT_EQ(h.last()->reason, Reason::wall_ahead);
  EXPECT_STREQ(reason_name(Reason::wall_ahead), "wall_ahead");
  EXPECT_EQ(h.cmd.v_mps, 0.0f) << "the robot stops on the step the guard reacts";
  EXPECT_EQ(h.cmd.w_radps, 0.0f);
  EXPECT_EQ(h.ex.stats().wall_guards, 1u);
  EXPECT_EQ(h.ex.stats().wall_guard_ends, 1u);
  EXPECT_EQ(h.ex.stats().rotation_guards, 0u);
  EXPECT_EQ(h.ex.stats().ends, ends + 1);
}

// Perceived 25 deg off the axis (beyond sonar_guard_axis_deg, 12): a side wall the robot was
// steered at, not the end: recover, then scan; without room to turn, back off first.
TEST(ExplorerWallGuard, OffTheAxisTheWallIsASideWallRecoverThenScan) {
  for (const bool room : {true, false}) {
    SCOPED_TRACE(room ? "room to rotate" : "no room to rotate");
    Harness h({}, true);
    follow_with_hook(h);
    const uint32_t ends = h.ex.stats().ends;
    h.free_fn = free_along(0.3f, 2.0f);
    h.p = Harness::corridor(10.0f, 25.0f);
    h.room = room;
    h.step();
    EXPECT_EQ(h.ex.state(), State::recover);
    EXPECT_TRUE(h.saw(State::follow, State::recover, Reason::wall_ahead));
    EXPECT_EQ(h.cmd.v_mps, 0.0f);
    EXPECT_EQ(h.ex.stats().wall_guards, 1u);
    EXPECT_EQ(h.ex.stats().wall_guard_ends, 0u);
    EXPECT_EQ(h.ex.stats().ends, ends);
    ASSERT_TRUE(h.run_until(State::scan, 10.0));
    if (room) {
      EXPECT_TRUE(h.saw(State::recover, State::scan, Reason::recovered_stop));
      EXPECT_EQ(h.ex.stats().state_entries[static_cast<int>(State::back_off)], 0u);
    } else {
      EXPECT_TRUE(h.saw(State::recover, State::back_off, Reason::turn_blocked));
      EXPECT_TRUE(h.saw(State::back_off, State::scan, Reason::backed_off));
    }
  }
}

// No reaction: the free distance not known (-1), at or beyond the guard distance, the guard
// off (sonar_guard_m 0), or no hook at all.
TEST(ExplorerWallGuard, NoReactionWithoutAKnownShortFreeDistance) {
  struct Case {
    const char* what;
    float guard_m;
    bool hook;
    float ahead;
  };
  for (const Case& k : {Case{"unknown", 0.5f, true, -1.0f}, Case{"at the guard distance", 0.5f, true, 0.5f},
                        Case{"guard off", 0.0f, true, 0.3f}, Case{"no hook", 0.5f, false, 0.3f}}) {
    SCOPED_TRACE(k.what);
    ExplorerConfig c;
    c.sonar_guard_m = k.guard_m;
    Harness h(c, k.hook);
    follow_with_hook(h);
    h.free_fn = free_along(k.ahead, k.ahead, k.ahead);
    h.run(0.5);
    EXPECT_EQ(h.ex.state(), State::follow);
    EXPECT_GT(h.cmd.v_mps, 0.1f);
    EXPECT_EQ(h.ex.stats().wall_guards, 0u);
    EXPECT_EQ(h.ex.stats().wall_brakes, 0u);
  }
  // The guard off (sonar_guard_m 0): no rotation guard either, though the sweep is closed.
  ExplorerConfig c;
  c.sonar_guard_m = 0.0f;
  Harness h(c, true);
  to_end(h);
  use_scene(h, Scene{{kPi / 2}});
  ASSERT_TRUE(h.run_until(State::probe_first, h.cfg.stop_timeout_s + 0.5));
  h.free_fn = free_along(0.0f, 0.0f, 0.0f);
  ASSERT_TRUE(h.run_until(State::follow, 10.0));
  EXPECT_TRUE(h.saw(State::probe_first, State::follow, Reason::first_side_open));
  EXPECT_EQ(h.ex.stats().wall_guards, 0u);
  EXPECT_EQ(h.ex.stats().rotation_guards, 0u);
}

// While the safety layer stops the robot (path_stopped) or reports the path blocked, its own
// reaction path is in charge: the guard does not react.
TEST(ExplorerWallGuard, NoReactionWhileTheLayerStopsOrBlocks) {
  Harness h({}, true);
  follow_with_hook(h);
  h.free_fn = free_along(0.3f, 2.0f);
  h.stopped = true;  // far from a seen wall: follow waits for the layer
  h.step();
  h.step();
  EXPECT_EQ(h.ex.state(), State::follow);
  EXPECT_EQ(h.ex.stats().wall_guards, 0u);
  h.stopped = false;
  h.blocked = true;  // the layer's lasting stop: the blocked reaction, not the guard's
  h.step();
  EXPECT_EQ(h.ex.state(), State::back_off);
  ASSERT_NE(h.last(), nullptr);
  EXPECT_EQ(h.last()->reason, Reason::path_blocked);
  h.step();
  EXPECT_EQ(h.ex.state(), State::back_off);
  EXPECT_EQ(h.ex.stats().wall_guards, 0u);
  EXPECT_EQ(h.ex.stats().blocked, 1u);
}

// The back-off reverses, unless the sonars see the rear closed within the guard distance
// and the front farther open (by more than 0.1 m): then it drives ahead. Entered after a
// bumper stall (recover waits until the robot stands still: no slew remainder).
TEST(ExplorerWallGuard, TheBackOffDrivesAheadWhenTheRearIsClosedAndTheFrontOpen) {
  struct Case {
    const char* what;
    float ahead, behind;
    bool forward;
  };
  for (const Case& k : {Case{"rear closed, front open", 1.0f, 0.2f, true},
                        Case{"rear open", 1.0f, 2.0f, false},
                        Case{"rear unknown", 1.0f, -1.0f, false},
                        Case{"rear beyond the guard distance", 2.0f, 0.6f, false}}) {
    SCOPED_TRACE(k.what);
    Harness h({}, true);
    follow_with_hook(h);
    h.free_fn = free_along(k.ahead, k.behind);
    h.stalled = true;  // the bumper
    h.step();
    h.stalled = false;
    ASSERT_EQ(h.ex.state(), State::recover);
    ASSERT_TRUE(h.run_until(State::back_off, 5.0));
    EXPECT_TRUE(h.saw(State::recover, State::back_off, Reason::stalled));
    const double x0 = h.odom.x_m;
    h.step();
    if (k.forward) {
      EXPECT_GT(h.cmd.v_mps, 0.0f);
      EXPECT_EQ(h.ex.stats().forward_back_offs, 1u);
    } else {
      EXPECT_LT(h.cmd.v_mps, 0.0f);
      EXPECT_EQ(h.ex.stats().forward_back_offs, 0u);
    }
    ASSERT_TRUE(h.run_until(State::scan, h.cfg.back_off_timeout_s + 1.0));
    EXPECT_TRUE(h.saw(State::back_off, State::scan, Reason::backed_off));
    EXPECT_NEAR(std::fabs(h.odom.x_m - x0), h.cfg.back_off_m, 0.03);
    EXPECT_EQ(h.odom.x_m > x0, k.forward);
    EXPECT_EQ(h.ex.stats().wall_guards, 0u);
  }
}

// Rear and front both closed (the front no farther open by 0.1 m): no forward back-off; the
// reversing back-off the guard ends at once (the rear is closed), on to the scan.
TEST(ExplorerWallGuard, ABackOffWithBothWaysClosedEndsAtOnce) {
  Harness h({}, true);
  follow_with_hook(h);
  h.free_fn = free_along(0.35f, 0.3f);
  h.stalled = true;
  h.step();
  h.stalled = false;
  ASSERT_TRUE(h.run_until(State::back_off, 5.0));
  const double x0 = h.odom.x_m;
  h.step();
  EXPECT_EQ(h.ex.state(), State::scan);
  EXPECT_TRUE(h.saw(State::back_off, State::scan, Reason::wall_ahead));
  EXPECT_EQ(h.cmd.v_mps, 0.0f);
  EXPECT_EQ(h.ex.stats().forward_back_offs, 0u);
  EXPECT_EQ(h.ex.stats().wall_guards, 1u);
  EXPECT_NEAR(h.odom.x_m, x0, 1e-9);
}

// A back-off entered at speed (the layer's blocked path reported for one step, the front
// closed within the guard distance, the rear open): the slew limit's forward remainder is no
// back-off motion. The guard brakes it and the robot backs off blocked_back_off_m, then stops
// at the blocked way as an end.
TEST(ExplorerWallGuard, ABackOffEnteredAtSpeedBacksOffThoughTheFrontIsClosed) {
  Harness h({}, true);
  follow_with_hook(h);
  h.free_fn = free_along(0.3f, 2.0f);
  const double x0 = h.odom.x_m;
  h.blocked = true;
  h.step();
  h.blocked = false;
  ASSERT_EQ(h.ex.state(), State::back_off);
  h.step();
  EXPECT_EQ(h.ex.state(), State::back_off) << "the forward remainder is braked, not taken for the back-off";
  EXPECT_LE(h.cmd.v_mps, 0.0f);
  ASSERT_TRUE(h.run_until(State::stop_at_end, h.cfg.back_off_timeout_s + 6.0));
  EXPECT_TRUE(h.saw(State::back_off, State::stop_at_end, Reason::path_blocked));
  EXPECT_FALSE(h.saw(State::back_off, State::stop_at_end, Reason::wall_ahead));
  EXPECT_NEAR(x0 - h.odom.x_m, h.cfg.blocked_back_off_m, 0.05);
  EXPECT_EQ(h.ex.stats().wall_guards, 0u);
  EXPECT_GE(h.ex.stats().wall_brakes, 1u);
}

// A probe's rotation in place whose sweep the sonars see closed: back off back_off_m, stop
// at the end again and probe anew; the end is not counted twice.
TEST(ExplorerWallGuard, ARotationTheSonarsSeeClosedBacksOffAndProbesAgain) {
  Harness h({}, true);
  to_end(h);
  use_scene(h, Scene{{kPi / 2}});
  ASSERT_TRUE(h.run_until(State::probe_first, h.cfg.stop_timeout_s + 0.5));
  const uint32_t ends = h.ex.stats().ends;
  ASSERT_EQ(ends, 1u);
  h.free_fn = free_along(2.0f, 2.0f, 0.0f);  // the sweep is closed, straight lines are open
  const double x0 = h.odom.x_m;
  h.step();
  EXPECT_EQ(h.ex.state(), State::back_off);
  EXPECT_TRUE(h.saw(State::probe_first, State::back_off, Reason::wall_ahead));
  EXPECT_EQ(h.cmd.v_mps, 0.0f);
  EXPECT_EQ(h.cmd.w_radps, 0.0f) << "the rotation stops on the step the guard reacts";
  EXPECT_EQ(h.ex.stats().wall_guards, 1u);
  EXPECT_EQ(h.ex.stats().rotation_guards, 1u);
  h.free_fn = free_along(2.0f, 2.0f, 2.0f);  // backed off, the sweep is clear
  h.step();
  EXPECT_LT(h.cmd.v_mps, 0.0f) << "straight back";
  ASSERT_TRUE(h.run_until(State::stop_at_end, h.cfg.back_off_timeout_s + 1.0));
  EXPECT_TRUE(h.saw(State::back_off, State::stop_at_end, Reason::backed_off));
  EXPECT_NEAR(x0 - h.odom.x_m, h.cfg.back_off_m, 0.03) << "back_off_m, not blocked_back_off_m";
  EXPECT_EQ(h.ex.stats().ends, ends) << "the same end";
  ASSERT_TRUE(h.run_until(State::probe_first, h.cfg.stop_timeout_s + 0.5));
  EXPECT_EQ(h.ex.stats().state_entries[static_cast<int>(State::probe_first)], 2u);
  // (The probe order alternates with every probe that starts, so this one tries the right
  // side first and then finds the left open.)
  ASSERT_TRUE(h.run_until(State::follow, 20.0));
  EXPECT_NEAR(h.odom.theta_rad, kPi / 2, 4.0 * kDeg) << "into the open side";
  EXPECT_EQ(h.ex.stats().turns, 1u);
  EXPECT_EQ(h.ex.stats().ends, ends);
  EXPECT_EQ(h.ex.stats().rotation_guards, 1u);
}

// A scene for the recovery scan: the way ahead (theta 0, +-20 deg) and the way back (theta pi,
// +-30 deg: the wider, so the plain recovery heads for it) with the given entropies.
void scan_scene(Harness& h, float h_ahead, float h_back) {
  h.script = [h_ahead, h_back](Harness& hh) {
    if (hh.ex.state() == State::follow) {
      hh.p = Harness::corridor(10.0f);
      return;
    }
    hh.p = Harness::corridor(1.4f);
    hh.p.heading_valid = false;
    const double th = hh.odom.theta_rad;
    hh.p.entropy = std::fabs(wrap_pi(th)) < 20.0 * kDeg ? h_ahead
                   : std::fabs(wrap_pi(th - kPi)) < 30.0 * kDeg ? h_back
                                                               : 3.0f;
  };
}

// The heading the recovery after a wall guard (25 deg off the axis) ends up following on.
double heading_after_guard_recovery(float h_ahead, float h_back, float drop_bits) {
  ExplorerConfig c;
  c.scan_ahead_drop_bits = drop_bits;
  Harness h(c, true);
  follow_with_hook(h);
  EXPECT_NEAR(h.odom.theta_rad, 0.0, 2.0 * kDeg);
  h.free_fn = free_along(0.3f, 2.0f);
  h.p = Harness::corridor(10.0f, 25.0f);
  h.step();
  EXPECT_TRUE(h.saw(State::follow, State::recover, Reason::wall_ahead));
  h.free_fn = free_along(2.0f, 2.0f);
  scan_scene(h, h_ahead, h_back);
  EXPECT_TRUE(h.run_until(State::scan, 5.0));
  EXPECT_TRUE(h.saw(State::recover, State::scan, Reason::recovered_stop));
  EXPECT_TRUE(h.run_until(State::follow, 360.0 / h.cfg.scan_turn_dps + 15.0));
  EXPECT_TRUE(h.saw(State::scan, State::turn, Reason::scan_best_entropy));
  return h.odom.theta_rad;
}

TEST(ExplorerWallGuard, TheRecoveryScanAfterAGuardKeepsTheWayAhead) {
  // Control: a plain recovery (facing a wall) heads for the wider maximum, the way back.
  {
    Harness h;
    h.p = Harness::corridor(0.5f);
    ASSERT_TRUE(h.run_until(State::recover, 1.0));
    EXPECT_TRUE(h.saw(State::startup, State::recover, Reason::facing_wall));
    scan_scene(h, 5.0f, 5.0f);
    ASSERT_TRUE(h.run_until(State::follow, 360.0 / h.cfg.scan_turn_dps + 15.0));
    EXPECT_NEAR(std::fabs(wrap_pi(h.odom.theta_rad)), kPi, 8.0 * kDeg) << "the plain scan takes the way back";
  }
  // After the guard, equal maxima: the one ahead.
  EXPECT_NEAR(wrap_pi(heading_after_guard_recovery(5.0f, 5.0f, 0.3f)), 0.0, 8.0 * kDeg);
  // The one behind better by more than scan_ahead_drop_bits: it wins; by less: ahead still.
  EXPECT_NEAR(std::fabs(wrap_pi(heading_after_guard_recovery(4.5f, 5.0f, 0.3f))), kPi, 8.0 * kDeg);
  EXPECT_NEAR(wrap_pi(heading_after_guard_recovery(4.5f, 5.0f, 0.8f)), 0.0, 8.0 * kDeg);
}

// Keep right: in a corridor at least keep_right_min_width_m wide the follow target is right of
// the centre line (Percept::lateral_m > 0 right), by 0.5 width - keep_right_wall_m, at most
// keep_right_max_m; centred, the robot turns right (CW, w < 0).
TEST(ExplorerKeepRight, WideCorridorsAreFollowedRightOfTheCentre) {
  struct Case {
    const char* what;
    float width, wall_m, offset;
  };
  for (const Case& k : {Case{"3 m", 3.0f, 1.0f, 0.5f}, Case{"3.6 m: at most keep_right_max_m", 3.6f, 1.0f, 0.6f},
                        Case{"2 m: no wider than twice keep_right_wall_m", 2.0f, 1.0f, 0.0f},
                        Case{"2.5 m: narrower than keep_right_min_width_m", 2.5f, 1.0f, 0.0f},
                        Case{"keep_right_wall_m 0", 3.0f, 0.0f, 0.0f}}) {
    SCOPED_TRACE(k.what);
    ExplorerConfig c;
    c.keep_right_wall_m = k.wall_m;
    c.side_probe_interval_m = 0.0f;
    Harness h(c);
    h.to_follow();
    h.p.lateral_valid = true;
    h.p.lateral_m = 0.0f;  // on the centre line
    h.p.width_m = k.width;
    for (int i = 0; i < 30 && !h.ex.lateral_known(); ++i) h.step();
    ASSERT_TRUE(h.ex.lateral_known());
    h.step();
    h.step();
    EXPECT_NEAR(h.ex.keep_right_m(), k.offset, 1e-4f);
    if (k.offset > 0.0f) {
      EXPECT_LT(h.cmd.w_radps, -0.05f) << "left of the target: turn right (clockwise)";
    } else {
      EXPECT_NEAR(h.cmd.w_radps, 0.0f, 1e-4f) << "on the target already";
    }
  }
}

TEST(ExplorerWallGuard, ValidateNamesTheNewFields) {
  struct Case {
    void (*set)(ExplorerConfig&);
    const char* why;
  };
  const Case cases[] = {
      {[](ExplorerConfig& c) { c.sonar_guard_m = -0.1f; }, "sonar_guard_m must be 0..2"},
      {[](ExplorerConfig& c) { c.sonar_guard_m = 2.5f; }, "sonar_guard_m must be 0..2"},
      {[](ExplorerConfig& c) { c.sonar_guard_axis_deg = 50.0f; }, "sonar_guard_axis_deg must be 0..45"},
      {[](ExplorerConfig& c) { c.sonar_guard_axis_deg = -1.0f; }, "sonar_guard_axis_deg must be 0..45"},
      {[](ExplorerConfig& c) { c.scan_ahead_drop_bits = 9.0f; }, "scan_ahead_drop_bits must be 0..8"},
      {[](ExplorerConfig& c) { c.scan_ahead_drop_bits = NAN; }, "scan_ahead_drop_bits must be 0..8"},
      {[](ExplorerConfig& c) { c.keep_right_wall_m = -0.5f; }, "keep_right_wall_m must be 0..3"},
      {[](ExplorerConfig& c) { c.keep_right_wall_m = 3.5f; }, "keep_right_wall_m must be 0..3"},
      {[](ExplorerConfig& c) { c.keep_right_max_m = 2.0f; }, "keep_right_max_m must be 0..1.5"},
      {[](ExplorerConfig& c) { c.keep_right_min_width_m = 11.0f; }, "keep_right_min_width_m must be 0..10"},
      {[](ExplorerConfig& c) { c.keep_right_min_width_m = -1.0f; }, "keep_right_min_width_m must be 0..10"},
  };
  for (const Case& k : cases) {
    ExplorerConfig c;
    k.set(c);
    const char* why = nullptr;
    EXPECT_FALSE(validate(c, &why).ok()) << k.why;
    EXPECT_STREQ(why, k.why);
    Explorer ex;
    EXPECT_EQ(ex.init(c).code, lrnav::Errc::invalid_argument) << k.why;
  }
  ExplorerConfig edge;  // the ends of the ranges are valid
  edge.sonar_guard_m = 0.0f;
  edge.sonar_guard_axis_deg = 45.0f;
  edge.scan_ahead_drop_bits = 0.0f;
  edge.keep_right_wall_m = 3.0f;
  edge.keep_right_max_m = 1.5f;
  edge.keep_right_min_width_m = 10.0f;
  const char* why = nullptr;
  EXPECT_TRUE(validate(edge, &why).ok()) << why;
}

}  // namespace
