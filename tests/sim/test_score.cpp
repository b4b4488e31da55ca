// SPDX-License-Identifier: MIT
// Scoring: coverage within 1 m of the path, clearance, distance, corridors visited.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/score.h"

namespace lrnav::sim {
namespace {

Footprint at(double x, double z, double yaw = 0) {
  Footprint f;
  f.x_m = x;
  f.z_m = z;
  f.yaw_deg = yaw;
  return f;
}

TEST(Score, CentreLineOfATwoMetreCorridorCoversItAll) {
  WallMap m;
  m.build({Rect{-1, 0, 1, 20}});
  Scorer s;
  s.init(m);
  EXPECT_EQ(s.floor_cells(), 20 * 200);
  for (int i = 0; i <= 200; ++i) s.observe(at(0, 0.1 * i));
  EXPECT_GT(s.coverage(), 0.99);  // within 1 m of the centre line: the whole width
  EXPECT_NEAR(s.distance_m(), 20.0, 1e-6);
  EXPECT_NEAR(s.min_clearance_m(), 0.0, 1e-9) << "the path ran into both end walls";
}

TEST(Score, HalfACorridorIsHalfCovered) {
  WallMap m;
  m.build({Rect{-1, 0, 1, 20}});
  Scorer s;
  s.init(m);
  s.observe(at(0, 1));
  s.observe(at(0, 9));  // a jump: the marks are interpolated along it
  // Covered: z from 0 to 10 (within 1 m of the segment 1..9, inclusive of the round ends).
  EXPECT_NEAR(s.coverage(), (8.0 * 2 + 3.14159 * 1 * 1) / 40.0, 0.01);
  EXPECT_NEAR(s.min_clearance_m(), 0.75, 1e-9);  // the front, 0.25 m ahead of (0, 1), to z = 0
  EXPECT_NEAR(s.corridor_coverage(0), s.coverage(), 1e-12);
}

TEST(Score, WideCorridorEdgesStayUncoveredFromTheCentre) {
  WallMap m;
  m.build({Rect{-2, 0, 2, 10}});  // 4 m wide: the outer metre either side is more than 1 m away
  Scorer s;
  s.init(m);
  for (int i = 0; i <= 100; ++i) s.observe(at(0, 0.1 * i));
  EXPECT_NEAR(s.coverage(), 0.5, 0.03);
}

TEST(Score, CorridorsVisitedNeedHalfTheirFloor) {
  WallMap m;
  m.build({Rect{-1, 0, 1, 20}, Rect{-20, 18, 20, 20}});  // a T
  Scorer s;
  s.init(m);
  for (int i = 0; i <= 190; ++i) s.observe(at(0, 0.1 * i));
  EXPECT_EQ(s.corridors_visited(), 1) << "crossing the top corridor's mouth does not visit it";
  for (int i = 0; i <= 150; ++i) s.observe(at(0.1 * i, 19));
  EXPECT_EQ(s.corridors_visited(), 1);
  for (int i = 0; i <= 150; ++i) s.observe(at(-0.1 * i, 19));
  EXPECT_EQ(s.corridors_visited(), 2);
  EXPECT_GT(s.coverage(), 0.85);
}

}  // namespace
}  // namespace lrnav::sim
