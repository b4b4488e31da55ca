// SPDX-License-Identifier: MIT
// Floor homography against hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "core/floor_homography.h"

namespace lrnav {
namespace {

// f = 16 / tan(28 deg) for the 56-degree camera over 32 pixels.
constexpr float kF = 30.091573f;

TEST(FloorHomography, LevelCameraHandComputed) {
  FloorHomography h;
  ASSERT_TRUE(floor_homography_from_camera(0.45f, 0.0f, 56.0f, 32, 24, h).ok());
  FloorPoint q;
  // Bottom row, image centre column: Z = h f / (v - cy) = 0.45 * 30.0916 / 11.5.
  ASSERT_TRUE(image_to_floor(h, ImagePoint{15.5f, 23.0f}, q));
  EXPECT_NEAR(q.x, 0.0f, 1e-5f);
  EXPECT_NEAR(q.z, 0.45f * kF / 11.5f, 1e-4f);
  // Right border: X = h (u - cx) / (v - cy) = 0.45 * 15.5 / 11.5.
  ASSERT_TRUE(image_to_floor(h, ImagePoint{31.0f, 23.0f}, q));
  EXPECT_NEAR(q.x, 0.45f * 15.5f / 11.5f, 1e-4f);
  EXPECT_NEAR(q.z, 0.45f * kF / 11.5f, 1e-4f);
  // Left of centre is negative X.
  ASSERT_TRUE(image_to_floor(h, ImagePoint{0.0f, 17.5f}, q));
  EXPECT_NEAR(q.x, -0.45f * 15.5f / 6.0f, 1e-4f);
  EXPECT_NEAR(q.z, 0.45f * kF / 6.0f, 1e-3f);
  // At and above the horizon there is no floor.
  EXPECT_FALSE(image_to_floor(h, ImagePoint{15.5f, 11.5f}, q));
  EXPECT_FALSE(image_to_floor(h, ImagePoint{3.0f, 2.0f}, q));
}

TEST(FloorHomography, PitchedCameraOpticalAxis) {
  FloorHomography h;
  ASSERT_TRUE(floor_homography_from_camera(0.45f, 10.0f, 56.0f, 32, 24, h).ok());
  FloorPoint q;
  // The optical axis, 10 degrees down, meets the floor at Z = h / tan(10 deg).
  ASSERT_TRUE(image_to_floor(h, ImagePoint{15.5f, 11.5f}, q));
  EXPECT_NEAR(q.x, 0.0f, 1e-5f);
  EXPECT_NEAR(q.z, 0.45f / std::tan(10.0f * 3.14159265f / 180.0f), 1e-3f);
  // The horizon moves up by f tan(10 deg) rows: just below it is far away, just above is sky.
  const float vh = 11.5f - kF * std::tan(10.0f * 3.14159265f / 180.0f);
  ASSERT_TRUE(image_to_floor(h, ImagePoint{15.5f, vh + 0.05f}, q));
  EXPECT_GT(q.z, 50.0f);
  EXPECT_FALSE(image_to_floor(h, ImagePoint{15.5f, vh - 0.05f}, q));
}

TEST(FloorHomography, FromFourPointsOfASquare) {
  // An axis-aligned image square that is a 1 m floor square: the map is x = u/10, z = v/10 + 1.
  const std::array<ImagePoint, 4> img{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
  const std::array<FloorPoint, 4> flo{{{0, 1}, {1, 1}, {1, 2}, {0, 2}}};
  FloorHomography h;
  ASSERT_TRUE(floor_homography_from_points(img, flo, h).ok());
  FloorPoint q;
  ASSERT_TRUE(image_to_floor(h, ImagePoint{5, 5}, q));
  EXPECT_NEAR(q.x, 0.5f, 1e-5f);
  EXPECT_NEAR(q.z, 1.5f, 1e-5f);
  ASSERT_TRUE(image_to_floor(h, ImagePoint{20, 3}, q));
  EXPECT_NEAR(q.x, 2.0f, 1e-5f);
  EXPECT_NEAR(q.z, 1.3f, 1e-5f);
}

TEST(FloorHomography, FourPointsReproduceTheCameraModel) {
  FloorHomography cam;
  ASSERT_TRUE(floor_homography_from_camera(0.45f, 5.0f, 56.0f, 32, 24, cam).ok());
  // The projection of a 0.6 m floor square 1.5 m ahead, as in Figure 7.3.
  const std::array<ImagePoint, 4> img{{{10.2f, 20.1f}, {21.7f, 19.6f}, {22.9f, 16.3f}, {9.4f, 16.8f}}};
  std::array<FloorPoint, 4> flo{};
  for (size_t i = 0; i < 4; ++i) ASSERT_TRUE(image_to_floor(cam, img[i], flo[i]));
  FloorHomography h;
  ASSERT_TRUE(floor_homography_from_points(img, flo, h).ok());
  for (const ImagePoint p : {ImagePoint{15.5f, 23.0f}, ImagePoint{2.0f, 18.0f}, ImagePoint{30.0f, 14.0f}}) {
    FloorPoint a, b;
    ASSERT_TRUE(image_to_floor(cam, p, a));
    ASSERT_TRUE(image_to_floor(h, p, b)) << p.u << "," << p.v;
    EXPECT_NEAR(a.x, b.x, 2e-3f * (1.0f + std::fabs(a.x)));
    EXPECT_NEAR(a.z, b.z, 2e-3f * (1.0f + a.z));
  }
  // The sign convention holds: above the horizon is still no floor.
  FloorPoint q;
  EXPECT_FALSE(image_to_floor(h, ImagePoint{15.5f, 2.0f}, q));
}

TEST(FloorHomography, BadInput) {
  FloorHomography h;
  EXPECT_EQ(floor_homography_from_camera(0.0f, 0.0f, 56.0f, 32, 24, h).code, Errc::invalid_argument);
  EXPECT_EQ(floor_homography_from_camera(0.45f, 85.0f, 56.0f, 32, 24, h).code, Errc::invalid_argument);
  EXPECT_EQ(floor_homography_from_camera(0.45f, 0.0f, 180.0f, 32, 24, h).code, Errc::invalid_argument);
  EXPECT_EQ(floor_homography_from_camera(NAN, 0.0f, 56.0f, 32, 24, h).code, Errc::invalid_argument);
  EXPECT_FALSE(h.valid);
  const std::array<ImagePoint, 4> line{{{0, 0}, {5, 5}, {10, 10}, {0, 10}}};
  const std::array<FloorPoint, 4> flo{{{0, 1}, {1, 1}, {1, 2}, {0, 2}}};
  EXPECT_EQ(floor_homography_from_points(line, flo, h).code, Errc::invalid_argument);
  const std::array<ImagePoint, 4> sq{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
  const std::array<FloorPoint, 4> bad{{{0, 1}, {NAN, 1}, {1, 2}, {0, 2}}};
  EXPECT_EQ(floor_homography_from_points(sq, bad, h).code, Errc::invalid_argument);
  FloorPoint q;
  EXPECT_FALSE(image_to_floor(FloorHomography{}, ImagePoint{15, 20}, q));
}

}  // namespace
}  // namespace lrnav
