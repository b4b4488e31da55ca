// SPDX-License-Identifier: MIT
// The simulated base: REP-103 command signs, speed and acceleration limits, the command
// watchdog, collision (stops, reported, counted), odometry drift that is seeded.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/sim_base.h"

namespace lrnav::sim {
namespace {

constexpr int64_t kTick = 33333;

struct Rig {
  WallMap map;
  SimBase base;
  int64_t t = 0;
  explicit Rig(Pose start = {0, 1, 0}, BaseParams p = {}, std::vector<Rect> rects = {Rect{-1, 0, 1, 50}})
      : base((map.build(rects), map), start, p) {
    (void)base.open();
    (void)base.enable_motors(true);
    (void)base.update(0);
  }
  void drive(float v, float w, double seconds) {
    const int n = static_cast<int>(std::lround(seconds * 1e6 / kTick));
    for (int i = 0; i < n; ++i) {
      (void)base.command_velocity(v, w);
      t += kTick;
      (void)base.update(t);
    }
  }
};

TEST(SimBase, DrivesStraightWithAccelerationLimit) {
  Rig r;
  r.drive(0.5f, 0.0f, 2.0);
  // Ramp at 0.6 m/s^2 to 0.5 m/s takes 0.833 s (0.208 m), then 1.167 s at 0.5 m/s.
  EXPECT_NEAR(r.base.truth().z_m - 1.0, 0.2083 + 0.5 * 1.1667, 0.02);
  EXPECT_NEAR(r.base.truth().x_m, 0.0, 1e-9);
  EXPECT_NEAR(r.base.true_v_mps(), 0.5, 1e-9);
  EXPECT_EQ(r.base.collisions(), 0u);
}

TEST(SimBase, SpeedIsClampedToTheLimits) {
  BaseParams p;
  p.max_v_mps = 0.4;
  Rig r({0, 1, 0}, p);
  r.drive(3.0f, 0.0f, 3.0);
  EXPECT_NEAR(r.base.true_v_mps(), 0.4, 1e-9);
  r.drive(0.0f, 10.0f, 2.0);
  EXPECT_NEAR(std::fabs(r.base.true_w_dps()), p.max_w_dps, 1e-6);
}

TEST(SimBase, PositiveAngularVelocityTurnsLeft) {
  // hal: CCW (left) positive; world yaw: positive turns right.
  Rig r({0, 5, 0});
  r.drive(0.0f, 0.5f, 1.0);
  EXPECT_LT(r.base.truth().yaw_deg, -10.0);
  EXPECT_GT(r.base.odometry().theta_rad, 0.15);
  EXPECT_LT(r.base.true_w_dps(), 0.0);
}

TEST(SimBase, WatchdogStopsWithoutFreshCommands) {
  Rig r;
  r.drive(0.4f, 0.0f, 1.5);
  ASSERT_GT(r.base.true_v_mps(), 0.39);
  for (int i = 0; i < 60; ++i) (void)r.base.update(r.t += kTick);  // 2 s without commands
  EXPECT_EQ(r.base.true_v_mps(), 0.0);
}

TEST(SimBase, NoMotionWithMotorsDisabled) {
  Rig r;
  (void)r.base.enable_motors(false);
  EXPECT_EQ(r.base.command_velocity(0.5f, 0.0f).code, Errc::bad_state);
  for (int i = 0; i < 30; ++i) (void)r.base.update(r.t += kTick);
  EXPECT_DOUBLE_EQ(r.base.truth().z_m, 1.0);
}

TEST(SimBase, CollisionStopsReportsAndCounts) {
  Rig r({0, 48, 0});  // 2 m from the end wall at z = 50
  r.drive(0.5f, 0.0f, 8.0);
  EXPECT_EQ(r.base.collisions(), 1u) << "one contact, however long it is pushed";
  EXPECT_TRUE(r.base.in_contact());
  EXPECT_EQ(r.base.true_v_mps(), 0.0);
  // Stopped with its front at most one step (5 ms) short of the wall.
  EXPECT_NEAR(r.base.truth().z_m + 0.25, 50.0, 0.01);
  const hal::BaseStatus s = r.base.status();
  EXPECT_TRUE(s.stall_left && s.stall_right) << "driving into the wall stalls the motors";
  EXPECT_EQ(s.bumpers, 0x01) << "front bumper";
  // Standing still against the wall: the bumper stays pressed, the motors no longer stall.
  for (int i = 0; i < 30; ++i) (void)r.base.update(r.t += kTick);
  EXPECT_FALSE(r.base.status().stall_left);
  EXPECT_EQ(r.base.status().bumpers, 0x01);
  EXPECT_TRUE(r.base.in_contact());
  // Backing away is obeyed and clears the contact.
  r.drive(-0.3f, 0.0f, 1.0);
  EXPECT_FALSE(r.base.in_contact());
  EXPECT_LT(r.base.truth().z_m, 49.6);
  EXPECT_FALSE(r.base.status().stall_left);
  EXPECT_EQ(r.base.status().bumpers, 0);
  // A second contact is counted again.
  r.drive(0.5f, 0.0f, 3.0);
  EXPECT_EQ(r.base.collisions(), 2u);
}

TEST(SimBase, TurningInPlaceNearAWallCollides) {
  // Sideways in a 0.8 m corridor: the 0.70 m diagonal just fits; 0.74 m wide it sweeps a wall
  // only if off centre.
  Rig r({0.12, 5, 0}, {}, {Rect{-0.4, 0, 0.4, 10}});
  r.drive(0.0f, 1.0f, 2.0);
  EXPECT_GE(r.base.collisions(), 1u);
}

TEST(SimBase, OdometryDriftsButTracksTheTruth) {
  BaseParams p;
  p.seed = 5;
  Rig r({0, 1, 0}, p);
  r.drive(0.5f, 0.0f, 20.0);  // about 9.8 m
  const hal::Odometry o = r.base.odometry();
  const double true_d = r.base.truth().z_m - 1.0;
  EXPECT_NEAR(o.x_m, true_d, 0.05 * true_d);
  EXPECT_NE(o.x_m, true_d) << "odometry is not the truth";
  EXPECT_GT(o.v_mps, 0.45f);
  // Same seed, same drift; another seed, another drift.
  Rig same({0, 1, 0}, p);
  same.drive(0.5f, 0.0f, 20.0);
  EXPECT_DOUBLE_EQ(same.base.odometry().x_m, o.x_m);
  p.seed = 6;
  Rig other({0, 1, 0}, p);
  other.drive(0.5f, 0.0f, 20.0);
  EXPECT_NE(other.base.odometry().x_m, o.x_m);
}

TEST(SimBase, RejectsNonFiniteCommands) {
  Rig r;
  EXPECT_EQ(r.base.command_velocity(NAN, 0.0f).code, Errc::invalid_argument);
  EXPECT_EQ(r.base.command_velocity(0.0f, INFINITY).code, Errc::invalid_argument);
}

}  // namespace
}  // namespace lrnav::sim
