// SPDX-License-Identifier: MIT
// Renderer sanity: the view moves the right way with yaw, exposure meters to its target,
// noise differs between seeds, and a seed reproduces its frames exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "drivers/sim/render.h"

namespace lrnav::sim {
namespace {

struct Scene {
  World world;
  WallMap map;
  Renderer r;
  explicit Scene(RenderOptions opt = {}) {
    world.corridors = {Rect{-1, -1, 1, 40}};
    world.style.door_spacing_m = 0;  // lights only: the brightest columns are the lights
    map.build(world.corridors);
    r.init(world, map, CameraModel{}, opt);
  }
};

// Mean column of the pixels within 20 grey levels of the brightest one in the top half: the
// ceiling lights along the corridor's centre line.
double bright_column(const NavFrame& f) {
  int mx = 0;
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 32; ++x) mx = std::max<int>(mx, f.at(x, y));
  double s = 0;
  int c = 0;
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 32; ++x)
      if (f.at(x, y) >= mx - 20) {
        s += x;
        ++c;
      }
  return c > 0 ? s / c : -1;
}

// Mean column of the dark ceiling in the top rows: a triangle whose apex is the vanishing
// point, so its centre follows the vanishing point's column.
double ceiling_column(const NavFrame& f) {
  double s = 0;
  int c = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 32; ++x)
      if (f.at(x, y) < 88) {
        s += x;
        ++c;
      }
  return c > 0 ? s / c : -1;
}

TEST(Render, VanishingDirectionMovesLeftWhenTurnedRight) {
  Scene s;
  NavFrame f;
  double prev = 100;
  for (double yaw : {-20.0, -10.0, 0.0, 10.0, 20.0}) {
    s.r.reset(1);
    s.r.render(0, 0, yaw, f);
    const double c = bright_column(f);
    ASSERT_GE(c, 0) << "no bright pixels at yaw " << yaw;
    EXPECT_LT(c, prev) << "yaw " << yaw << ": the lights (and the vanishing point) go left as the camera turns right";
    prev = c;
  }
  s.r.reset(1);
  s.r.render(0, 0, 0, f);
  EXPECT_NEAR(bright_column(f), 15.5, 1.5) << "looking down the corridor, the lights are centred";
}

TEST(Render, CeilingTriangleFollowsTheVanishingPoint) {
  Scene s;
  NavFrame f;
  // Vanishing point column for a level pinhole: 15.5 - f tan(yaw), f = 16 / tan(28 deg).
  const double fpx = 16.0 / std::tan(28.0 * 3.14159265358979 / 180.0);
  for (double yaw : {-15.0, -5.0, 0.0, 5.0, 15.0}) {
    s.r.reset(2);
    s.r.render(0, 0, yaw, f);
    const double want = 15.5 - fpx * std::tan(yaw * 3.14159265358979 / 180.0);
    EXPECT_NEAR(ceiling_column(f), want, 1.5) << "yaw " << yaw;
  }
}

TEST(Render, AutoExposureMetersToTheTarget) {
  Scene s;
  NavFrame f;
  for (double yaw : {0.0, 60.0, 90.0}) {
    s.r.reset(3);
    s.r.render(0, 5, yaw, f);  // first frame: metered at once
    double mean = 0;
    for (uint8_t p : f.px) mean += p;
    mean /= 768.0;
    EXPECT_NEAR(mean, 104.0, 3.0) << "yaw " << yaw;
  }
  // Later frames adapt gradually: from a dark view into a bright one the gain moves part way.
  s.r.reset(3);
  s.r.render(0, 5, 0, f);
  const double g0 = s.r.exposure_gain();
  s.r.render(0, 39.3, 0, f);  // facing the end wall from close by
  const double g1 = s.r.exposure_gain();
  EXPECT_NE(g0, g1);
}

TEST(Render, NoiseDependsOnTheSeedAndIsReproducible) {
  Scene a, b;
  NavFrame fa, fb, fc;
  a.r.reset(7);
  b.r.reset(7);
  a.r.render(0.2, 3, 5, fa);
  b.r.render(0.2, 3, 5, fb);
  EXPECT_EQ(fa.px, fb.px) << "the same seed gives the same frame";
  b.r.reset(8);
  b.r.render(0.2, 3, 5, fc);
  EXPECT_NE(fa.px, fc.px) << "another seed gives other noise";
  int diff = 0;
  double sq = 0;
  for (size_t i = 0; i < fa.px.size(); ++i) {
    const int d = fa.px[i] - fc.px[i];
    diff += d != 0;
    sq += d * d;
  }
  EXPECT_GT(diff, 300);
  // The difference of two noisy frames has sigma sqrt(2) * 2.5.
  EXPECT_NEAR(std::sqrt(sq / 768.0), std::sqrt(2.0) * 2.5, 0.8);
}

TEST(Render, WithoutNoiseTheFrameIsDeterministicAndSmooth) {
  RenderOptions opt;
  opt.noise_sigma = 0;
  Scene s(opt);
  NavFrame f1, f2;
  s.r.render(0, 3, 0, f1);
  s.r.reset(99);
  s.r.render(0, 3, 0, f2);
  EXPECT_EQ(f1.px, f2.px);
}

TEST(Render, FacingAWallFillsTheFrameWithWall) {
  RenderOptions opt;
  opt.noise_sigma = 0;
  Scene s(opt);
  NavFrame f;
  s.r.render(0, 5, 90, f);  // 1 m from the east wall
  // Middle rows are all wall: nearly uniform.
  const auto [lo, hi] = std::minmax_element(f.row(11), f.row(11) + 32);
  EXPECT_LE(*hi - *lo, 12);
}

TEST(Render, OtherFrameSizes) {
  Scene s;
  Frame<64, 48> big;
  Frame<8, 6> tiny;
  s.r.render(0, 0, 0, big);
  s.r.reset(1);
  s.r.render(0, 0, 0, tiny);
  double mb = 0, mt = 0;
  for (uint8_t p : big.px) mb += p;
  for (uint8_t p : tiny.px) mt += p;
  EXPECT_NEAR(mb / big.px.size(), 104, 3);
  EXPECT_NEAR(mt / tiny.px.size(), 104, 5);
}

}  // namespace
}  // namespace lrnav::sim
