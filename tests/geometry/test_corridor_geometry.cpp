// SPDX-License-Identifier: MIT
// Line fitting, width/lateral and the three-line model on synthetic corridors.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/corridor_geometry.h"

namespace lrnav {
namespace {

TEST(CorridorGeometry, JointFitThroughOneColumnIsExact) {
  std::vector<float> x, y;
  std::vector<int8_t> side;
  for (int i = 0; i <= 10; ++i) {
    x.push_back(static_cast<float>(i));
    y.push_back(-0.5f * (static_cast<float>(i) - 15.0f) + 11.0f);
    side.push_back(-1);
  }
  for (int i = 20; i <= 31; ++i) {
    x.push_back(static_cast<float>(i));
    y.push_back(0.8f * (static_cast<float>(i) - 15.0f) + 11.0f);
    side.push_back(1);
  }
  float al = 0, ar = 0, yv = 0;
  ASSERT_TRUE(fit_lines_through_column(x.data(), y.data(), side.data(), static_cast<int>(x.size()), 15.0f, false, al,
                                       ar, yv));
  EXPECT_NEAR(al, -0.5f, 1e-5f);
  EXPECT_NEAR(ar, 0.8f, 1e-5f);
  EXPECT_NEAR(yv, 11.0f, 1e-4f);
  // y_v fixed at the wrong height: each slope is the least-squares slope through (15, 12).
  yv = 12.0f;
  ASSERT_TRUE(fit_lines_through_column(x.data(), y.data(), side.data(), static_cast<int>(x.size()), 15.0f, true, al,
                                       ar, yv));
  // Left: sum dx (y - 12) / sum dx^2 with dx = -15..-5, y - 12 = -0.5 dx - 1.
  double num = 0, den = 0;
  for (int i = 0; i <= 10; ++i) {
    const double dx = i - 15.0;
    num += dx * (-0.5 * dx - 1.0);
    den += dx * dx;
  }
  EXPECT_NEAR(al, num / den, 1e-5);
  EXPECT_EQ(yv, 12.0f);
  // One side only: no pair of lines.
  for (int8_t& s : side) s = -1;
  EXPECT_FALSE(fit_lines_through_column(x.data(), y.data(), side.data(), static_cast<int>(x.size()), 15.0f, false, al,
                                        ar, yv));
}

TEST(CorridorGeometry, WidthAndLateralHandComputed) {
  // Walls at X = -1.5 m and X = +0.5 m, camera 0.45 m high, level, along the corridor:
  // v - 11.5 = (h / X)(u - 15.5), so a_L = -0.3, a_R = 0.9. Width 2 m; the robot is 0.5 m right
  // of the centre line.
  FloorHomography h;
  ASSERT_TRUE(floor_homography_from_camera(0.45f, 0.0f, 56.0f, 32, 24, h).ok());
  const BoundaryLine l{-0.3f, 11.5f + 0.3f * 15.5f, 0, true};
  const BoundaryLine r{0.9f, 11.5f - 0.9f * 15.5f, 0, true};
  float w = 0, lat = 0;
  ASSERT_TRUE(corridor_width_lateral(l, r, 11.5f, h, w, lat));
  EXPECT_NEAR(w, 2.0f, 1e-3f);
  EXPECT_NEAR(lat, 0.5f, 1e-3f);
  // Mirror image: left of the centre line is negative.
  ASSERT_TRUE(corridor_width_lateral(BoundaryLine{-0.9f, 11.5f + 0.9f * 15.5f, 0, true},
                                     BoundaryLine{0.3f, 11.5f - 0.3f * 15.5f, 0, true}, 11.5f, h, w, lat));
  EXPECT_NEAR(lat, -0.5f, 1e-3f);
  EXPECT_FALSE(corridor_width_lateral(l, BoundaryLine{}, 11.5f, h, w, lat));
}

// A 32x24 corridor: wall grey 170 with a dark baseboard row, floor 100 below the two
// boundary lines through the vanishing point (15.5, 11.5), ceiling 200 above the horizon.
Frame32 synthetic_corridor(float al, float ar, float xv) {
  Frame32 f;
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 32; ++x) {
      const float X = static_cast<float>(x), Y = static_cast<float>(y);
      const float a = X < xv ? al : ar;
      const float boundary = 11.5f + a * (X - xv);  // the edge between rows lies at boundary
      uint8_t v = 170;
      if (Y > boundary) v = 100;
      else if (Y > boundary - 1.0f) v = 40;
      f.at(x, y) = v;
    }
  }
  return f;
}

TEST(CorridorGeometry, ThreeLinesOnASyntheticCorridor) {
  const Frame32 f = synthetic_corridor(-0.3f, 0.9f, 15.5f);
  FloorHomography h;
  ASSERT_TRUE(floor_homography_from_camera(0.45f, 0.0f, 56.0f, 32, 24, h).ok());
  GeometryColumns c;
  c.lights = ColumnEstimate{15.5f, 1.0f, true};
  c.entropy = ColumnEstimate{13.0f, 1.0f, true};
  c.symmetry = ColumnEstimate{18.0f, 1.0f, true};
  CorridorGeometry g;
  ASSERT_TRUE(corridor_geometry(f, c, h, GeometryParams{}, g).ok());
  EXPECT_TRUE(g.orientation_valid);
  EXPECT_NEAR(g.orientation_col, 0.8f * 15.5f + 0.1f * 13.0f + 0.1f * 18.0f, 1e-4f);
  ASSERT_TRUE(g.left.valid);
  ASSERT_TRUE(g.right.valid);
  EXPECT_NEAR(g.left.a, -0.3f, 0.06f);
  EXPECT_NEAR(g.right.a, 0.9f, 0.12f);
  EXPECT_NEAR(g.vp_x, 15.5f, 1.0f);
  EXPECT_NEAR(g.vp_y, 11.5f, 1e-4f);
  // Both boundaries pass through the vanishing point.
  EXPECT_NEAR(g.left.a * g.vp_x + g.left.b, g.vp_y, 1e-3f);
  EXPECT_NEAR(g.right.a * g.vp_x + g.right.b, g.vp_y, 1e-3f);
  ASSERT_TRUE(g.metric_valid);
  EXPECT_NEAR(g.width_m, 2.0f, 0.3f);
  EXPECT_NEAR(g.lateral_m, 0.5f, 0.15f);
}

TEST(CorridorGeometry, OrientationFallsBackWhenLightsAreInvalid) {
  const Frame32 f = synthetic_corridor(-0.5f, 0.5f, 15.5f);
  GeometryColumns c;
  c.entropy = ColumnEstimate{14.0f, 1.0f, true};
  c.symmetry = ColumnEstimate{16.0f, 1.0f, true};
  CorridorGeometry g;
  ASSERT_TRUE(corridor_geometry(f, c, FloorHomography{}, GeometryParams{}, g).ok());
  EXPECT_TRUE(g.orientation_valid);
  EXPECT_NEAR(g.orientation_col, 15.0f, 1e-4f);
  EXPECT_TRUE(g.left.valid && g.right.valid);
  EXPECT_FALSE(g.metric_valid);  // no homography: lines but no metres
  // No valid column at all: no geometry.
  ASSERT_TRUE(corridor_geometry(f, GeometryColumns{}, FloorHomography{}, GeometryParams{}, g).ok());
  EXPECT_FALSE(g.orientation_valid);
  EXPECT_FALSE(g.left.valid || g.right.valid || g.vp_valid || g.metric_valid);
}

TEST(CorridorGeometry, NoVisibleFloorGivesNoLines) {
  Frame32 f;
  f.px.fill(128);  // a blank wall
  FloorHomography h;
  ASSERT_TRUE(floor_homography_from_camera(0.45f, 0.0f, 56.0f, 32, 24, h).ok());
  GeometryColumns c;
  c.lights = ColumnEstimate{15.5f, 1.0f, true};
  CorridorGeometry g;
  ASSERT_TRUE(corridor_geometry(f, c, h, GeometryParams{}, g).ok());
  EXPECT_TRUE(g.orientation_valid);
  EXPECT_FALSE(g.left.valid);
  EXPECT_FALSE(g.right.valid);
  EXPECT_FALSE(g.vp_valid);
  EXPECT_FALSE(g.metric_valid);
  // An end wall filling the view: one horizontal boundary, no wall lines.
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 32; ++x) f.at(x, y) = static_cast<uint8_t>(y > 16 ? 100 : 170);
  }
  ASSERT_TRUE(corridor_geometry(f, c, h, GeometryParams{}, g).ok());
  EXPECT_FALSE(g.left.valid || g.right.valid || g.metric_valid);
}

TEST(CorridorGeometry, BadParams) {
  Frame32 f;
  GeometryParams p;
  p.min_points = 0;
  CorridorGeometry g;
  EXPECT_EQ(corridor_geometry(f, GeometryColumns{}, FloorHomography{}, p, g).code, Errc::invalid_argument);
}

}  // namespace
}  // namespace lrnav
