// SPDX-License-Identifier: MIT
// The walls of a union of rectangles: boundary extraction, ray casts, clearance, collision.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/wall_map.h"

namespace lrnav::sim {
namespace {

double total_length(const WallMap& m) {
  double s = 0;
  for (const WallSegment& w : m.segments()) s += w.length();
  return s;
}

TEST(WallMap, SingleCorridorHasFourWalls) {
  WallMap m;
  m.build({Rect{-1, 0, 1, 10}});
  ASSERT_EQ(m.segments().size(), 4u);
  EXPECT_NEAR(total_length(m), 24.0, 1e-5);
  int ends = 0;
  for (const WallSegment& w : m.segments()) ends += w.end_wall;
  EXPECT_EQ(ends, 2);  // the two 2 m walls closing the corridor
}

TEST(WallMap, CrossingCorridorsJoin) {
  // An X: the perimeter of a plus sign, no wall inside the crossing.
  WallMap m;
  m.build({Rect{-1, -10, 1, 10}, Rect{-10, -1, 10, 1}});
  EXPECT_NEAR(total_length(m), 4 * 2.0 + 8 * 9.0, 1e-4);
  EXPECT_TRUE(m.on_floor(0, 0));
  EXPECT_TRUE(m.on_floor(9.5, 0.5));
  EXPECT_FALSE(m.on_floor(5, 5));
  // Looking along +x from the centre the first wall is the east arm's end at x = 10.
  const RayHit h = m.cast(0, 0, 1, 0);
  ASSERT_GE(h.segment, 0);
  EXPECT_NEAR(h.t, 10.0, 1e-4);
  EXPECT_TRUE(m.segments()[static_cast<size_t>(h.segment)].end_wall);
}

TEST(WallMap, SideBySideRectanglesMergeTheirWalls) {
  // Two rectangles end to end along z with the same width: one corridor, one wall per side.
  WallMap m;
  m.build({Rect{-1, 0, 1, 10}, Rect{-1, 10, 1, 20}});
  EXPECT_EQ(m.segments().size(), 4u);
  EXPECT_NEAR(total_length(m), 2 * 2.0 + 2 * 20.0, 1e-4);
}

TEST(WallMap, RayHitsTheNearestWallAtAnAngle) {
  WallMap m;
  m.build({Rect{-1, 0, 1, 10}});
  const double a = 30.0 * 3.14159265358979 / 180.0;  // 30 deg right of +z
  const RayHit h = m.cast(0, 5, static_cast<float>(std::sin(a)), static_cast<float>(std::cos(a)));
  ASSERT_GE(h.segment, 0);
  EXPECT_NEAR(h.t, 1.0 / std::sin(a), 1e-4);  // meets the east wall x = 1
}

TEST(WallMap, FootprintClearanceAndCollision) {
  WallMap m;
  m.build({Rect{-1, 0, 1, 10}});
  Footprint f;
  f.x_m = 0;
  f.z_m = 5;
  EXPECT_NEAR(m.clearance(f), 1.0 - 0.245, 1e-9);  // half of the 0.49 m width
  f.yaw_deg = 90;                                   // sideways: half of the 0.50 m length
  EXPECT_NEAR(m.clearance(f), 0.75, 1e-9);
  f.x_m = 0.76;
  EXPECT_TRUE(m.collides(f));
  f.x_m = 0.74;
  EXPECT_FALSE(m.collides(f));
  // Near the end wall, turned 45 degrees: a corner is nearest.
  f = Footprint{};
  f.z_m = 9.0;
  f.yaw_deg = 45;
  const double corner = (0.25 + 0.245) * std::sqrt(0.5);  // the front-left corner's reach in z
  EXPECT_NEAR(m.clearance(f), 1.0 - corner, 1e-6);
  f.z_m = 20;  // off the floor altogether
  EXPECT_TRUE(m.collides(f));
}

TEST(WallMap, ConvexCornerOfAJunctionIsAnObstacle) {
  // L junction: a robot cutting the inner corner hits the corner even with its centre on the floor.
  WallMap m;
  m.build({Rect{-1, 0, 1, 10}, Rect{-1, 8, 10, 10}});
  Footprint f;
  f.x_m = 0.85;  // 0.21 m from the corner (1, 8), diagonally; half the width is 0.245 m
  f.z_m = 8.15;
  f.yaw_deg = 45;
  EXPECT_TRUE(m.on_floor(f.x_m, f.z_m));
  EXPECT_TRUE(m.collides(f));
  f.x_m = 0.75;  // 0.35 m from it: clear
  f.z_m = 8.25;
  EXPECT_FALSE(m.collides(f));
  EXPECT_NEAR(m.clearance(f), std::hypot(0.25, 0.25) - 0.245, 1e-6);
  EXPECT_NEAR(m.point_clearance(0.9, 8.1), std::hypot(0.1, 0.1), 1e-6);
}

TEST(WallMap, CorridorLookup) {
  WallMap m;
  m.build({Rect{-1, 0, 1, 10}, Rect{-1, 8, 10, 10}});
  EXPECT_EQ(m.corridor_at(0, 1), 0);
  EXPECT_EQ(m.corridor_at(5, 9), 1);
  EXPECT_EQ(m.corridor_at(0.3, 9.1), 0);  // the overlap belongs to the first corridor
  EXPECT_EQ(m.corridor_at(5, 5), -1);
  EXPECT_EQ(m.corridor_at(-50, 5), -1);
}

}  // namespace
}  // namespace lrnav::sim
