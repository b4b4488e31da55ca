// SPDX-License-Identifier: MIT
// Boxes and people of the simulated world (issue #10): ray casts, footprint clearance and
// contact, people walking their closed paths and waiting for the robot; the simulated sonar
// ring (geometry, cone, range limits, missed echoes, determinism, fault injection); obstacles
// in the rendered frames; a box counted as a collision of its own kind by the base.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/obstacles.h"
#include "drivers/sim/render.h"
#include "drivers/sim/sim_base.h"
#include "drivers/sim/sonar.h"

namespace lrnav::sim {
namespace {

World corridor_world() {
  World w;
  w.corridors.push_back(Rect{-1.0, -1.0, 1.0, 30.0, 0});
  return w;
}

TEST(Obstacles, RayCastHitsTheNearestBoxOrPerson) {
  World w = corridor_world();
  w.obstacles.push_back(Box{-0.3, 5.0, 0.3, 5.5, 0.5, 1});
  Person p;
  p.path = {{0.0, 3.0}, {0.0, 4.0}};
  p.speed_mps = 1.0;
  w.people.push_back(p);
  Obstacles o;
  o.init(w);
  ObstacleHit h = o.cast(0.0f, 0.0f, 0.0f, 1.0f);
  EXPECT_EQ(h.kind, ObstacleKind::person);
  EXPECT_NEAR(h.t, 2.75f, 1e-4f);  // the person stands at z 3, radius 0.25
  h = o.cast(0.5f, 0.0f, 0.0f, 1.0f);  // passes beside the person and the box
  EXPECT_EQ(h.kind, ObstacleKind::none);
  h = o.cast(0.28f, 0.0f, 0.0f, 1.0f);  // beside the person, into the box
  EXPECT_EQ(h.kind, ObstacleKind::box);
  EXPECT_NEAR(h.t, 5.0f, 1e-4f);
  EXPECT_FLOAT_EQ(h.height, 0.5f);
  EXPECT_FALSE(h.x_face);
}

TEST(Obstacles, FootprintClearanceAndContact) {
  World w = corridor_world();
  w.obstacles.push_back(Box{-0.3, 5.0, 0.3, 5.5, 0.5, 1});
  Obstacles o;
  o.init(w);
  Footprint f;
  f.z_m = 4.0;  // front edge at 4.25
  EXPECT_NEAR(o.clearance(f), 0.75, 1e-9);
  f.z_m = 4.76;
  EXPECT_EQ(o.clearance(f), 0.0);
  f.z_m = 4.0;
  f.yaw_deg = 45.0;  // a corner reaches 0.35 m ahead of the centre, right in front of the box
  EXPECT_NEAR(o.clearance(f), 5.0 - (4.0 + (0.25 + 0.245) * std::sqrt(0.5)), 1e-6);
}

TEST(Obstacles, PeopleWalkTheClosedPathAndWaitForTheRobot) {
  World w = corridor_world();
  Person p;
  p.path = {{0.0, 5.0}, {0.0, 9.0}};
  p.speed_mps = 1.0;
  w.people.push_back(p);
  Obstacles o;
  o.init(w);
  Footprint far;
  far.x_m = 0.7;
  far.z_m = 20.0;
  for (int i = 0; i < 200; ++i) o.advance(0.01, far);  // 2 s
  double x, z;
  o.person_position(0, x, z);
  EXPECT_NEAR(z, 7.0, 1e-6);
  for (int i = 0; i < 300; ++i) o.advance(0.01, far);  // 3 s more: to 9 and back to 8
  o.person_position(0, x, z);
  EXPECT_NEAR(z, 8.0, 1e-6);
  // The robot stands in the way at z 6.5: the person walks to 0.3 m from it and waits.
  Footprint robot;
  robot.z_m = 6.5;
  for (int i = 0; i < 500; ++i) o.advance(0.01, robot);
  o.person_position(0, x, z);
  EXPECT_GT(o.clearance(robot), Obstacles::kPersonalDistanceM - 0.02);
  EXPECT_LT(o.clearance(robot), Obstacles::kPersonalDistanceM + 0.02);
  // Still in the way after kPatienceS: the person turns back and walks away.
  int steps = 0;
  while (o.clearance(robot) < Obstacles::kPersonalDistanceM + 0.5 && steps < static_cast<int>(Obstacles::kPatienceS * 100.0) + 200) {
    o.advance(0.01, robot);
    ++steps;
  }
  EXPECT_GT(steps, 500) << "waits a while first";
  EXPECT_LT(steps, static_cast<int>(Obstacles::kPatienceS * 100.0) + 60);
  double x2, z2;
  o.person_position(0, x2, z2);
  EXPECT_GT(z2, z + 0.45) << "back the way they came";
}

TEST(SimSonar, RangesFollowTheRingGeometryAndTheCone) {
  World w = corridor_world();
  WallMap map;
  map.build(w.corridors);
  SonarParams sp;
  sp.noise_m = 0.0;
  sp.noise_rel = 0.0;
  sp.miss_probability = 0.0;
  SimSonarRing ring;
  ring.init(sp, 1);
  Pose pose{0.0, 10.0, 0.0};
  // Sonar 0 looks left (+90 deg): the left wall is at x = -1, the transducer at y 0.136.
  EXPECT_NEAR(ring.true_range(0, pose, map, nullptr), 1.0 - 0.136, 1e-3);
  EXPECT_NEAR(ring.true_range(7, pose, map, nullptr), 1.0 - 0.136, 1e-3);
  // Sonar 3 looks 10 deg left along the corridor: its 25-deg cone edge meets the left wall.
  const double r3 = ring.true_range(3, pose, map, nullptr);
  EXPECT_NEAR(r3, (1.0 - 0.027) / std::sin(25.0 * 3.14159265358979 / 180.0), 0.02);
  // All 16 fire within 320 ms, one front and one rear every 40 ms.
  ring.advance_to(1000000, pose, map, nullptr);
  EXPECT_TRUE(ring.reading(0).valid);
  EXPECT_EQ(ring.reading(1).t_us, 0);
  ring.advance_to(1000000 + 7 * 40000, pose, map, nullptr);
  for (int i = 0; i < 16; ++i) EXPECT_GT(ring.reading(i).t_us, 0) << i;
  EXPECT_NEAR(ring.reading(0).range_m, 0.864f, 1e-3f);
  // A box 1 m ahead: the front sonars see it.
  World wb = w;
  wb.obstacles.push_back(Box{-0.3, 11.25, 0.3, 11.6, 0.4, 1});
  Obstacles o;
  o.init(wb);
  EXPECT_NEAR(ring.true_range(3, pose, map, &o), 1.25 - 0.245, 0.01);
  // Silent: the time stamps stop advancing.
  ring.set_silent(true);
  const int64_t t0 = ring.reading(3).t_us;
  ring.advance_to(3000000, pose, map, nullptr);
  EXPECT_EQ(ring.reading(3).t_us, t0);
}

TEST(SimSonar, NoiseMissedEchoesAndRangeLimitsAreSeeded) {
  World w = corridor_world();
  WallMap map;
  map.build(w.corridors);
  SonarParams sp;
  sp.miss_probability = 0.2;
  SimSonarRing a, b, c;
  a.init(sp, 7);
  b.init(sp, 7);
  c.init(sp, 8);
  Pose pose{0.0, 10.0, 0.0};
  int missed = 0, differ = 0, n = 0;
  for (int64_t t = 40000; t < 40000 * 800; t += 40000) {
    a.advance_to(t, pose, map, nullptr);
    b.advance_to(t, pose, map, nullptr);
    c.advance_to(t, pose, map, nullptr);
    const hal::SonarReading ra = a.reading(0), rb = b.reading(0), rc = c.reading(0);
    EXPECT_EQ(ra.range_m, rb.range_m);
    EXPECT_EQ(ra.valid, rb.valid);
    if (ra.range_m != rc.range_m) ++differ;
    if (!ra.valid) ++missed;
    ++n;
    // Along the corridor (sonar 3 or 4) the far end is beyond 5 m: no echo.
    EXPECT_FALSE(a.reading(11).valid && a.reading(11).range_m > 5.0f);
  }
  EXPECT_GT(differ, n / 2);
  EXPECT_NEAR(static_cast<double>(missed) / n, 0.2, 0.08);
}

TEST(SimBaseObstacles, ABoxIsACollisionOfItsOwnKind) {
  World w = corridor_world();
  w.obstacles.push_back(Box{-0.5, 2.0, 0.5, 2.5, 0.5, 1});
  WallMap map;
  map.build(w.corridors);
  Obstacles o;
  o.init(w);
  BaseParams bp;
  bp.odo_noise = 0.0;
  SimBase base(map, Pose{0.0, 0.0, 0.0}, bp);
  base.set_obstacles(&o);
  ASSERT_TRUE(base.open().ok());
  ASSERT_TRUE(base.enable_motors(true).ok());
  int64_t t = 1000000;
  base.update(t);
  for (int i = 0; i < 200; ++i) {
    (void)base.command_velocity(0.4f, 0.0f);
    t += 33000;
    base.update(t);
  }
  EXPECT_EQ(base.obstacle_collisions(), 1u);
  EXPECT_EQ(base.collisions(), 0u);
  EXPECT_TRUE(base.in_obstacle_contact());
  EXPECT_NE(base.status().bumpers, 0);
  EXPECT_LT(base.truth().z_m, 2.0 - 0.25 + 0.01);
  EXPECT_LT(base.min_obstacle_clearance_m(), 0.01);
  EXPECT_EQ(base.sonar_count(), 16);
  EXPECT_TRUE(base.sonar(3).valid);
  EXPECT_LT(base.sonar(3).range_m, 0.2f);
  EXPECT_NEAR(base.sonar_pose(3).x_m, 0.245f, 1e-6f);
}

TEST(RenderObstacles, ADarkBoxAheadDarkensTheLowerMiddleOfTheFrame) {
  World w = corridor_world();
  w.style.light_spacing_m = 0.0;
  w.style.door_spacing_m = 0.0;
  WallMap map;
  map.build(w.corridors);
  RenderOptions ro;
  ro.noise_sigma = 0.0;
  ro.exposure_rate = 1.0;
  Renderer plain, with_box;
  plain.init(w, map, CameraModel{}, ro);
  World wb = w;
  wb.obstacles.push_back(Box{-0.4, 3.0, 0.4, 3.5, 0.6, 1});
  Obstacles o;
  o.init(wb);
  with_box.init(w, map, CameraModel{}, ro);
  with_box.set_obstacles(&o);
  Frame<32, 24> a, b;
  plain.render(0.0, 0.0, 0.0, a);
  with_box.render(0.0, 0.0, 0.0, b);
  // The box (0.6 m tall, 3 m ahead) covers the middle columns from row ~14 to ~16.
  int darker = 0;
  for (int y = 13; y < 18; ++y)
    for (int x = 13; x < 19; ++x) darker += b.at(x, y) + 20 < a.at(x, y) ? 1 : 0;
  EXPECT_GE(darker, 8);
  // Far from it (the top rows) the frames agree up to the exposure change.
  EXPECT_NEAR(a.at(2, 2), b.at(2, 2), 30);
}

}  // namespace
}  // namespace lrnav::sim
