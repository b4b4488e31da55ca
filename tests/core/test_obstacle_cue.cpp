// SPDX-License-Identifier: MIT
// The vision obstacle cue (core/obstacle_cue.h) on synthetic 32x24 frames: a noisy floor is
// learned and not reported; a dark object standing on the floor is detected after
// persist_frames with the free distance of the row where it meets the floor; an object whose
// base is below the image makes the bottom row occupied; the cue learns only clear frames, and
// a model learned from a wall recovers when the sonars see the floor free.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/obstacle_cue.h"

namespace lrnav {
namespace {

using Cue = ObstacleCue<32, 24>;

uint32_t g_rng = 12345;
int noise(int amp) {
  g_rng = g_rng * 1664525u + 1013904223u;
  return static_cast<int>((g_rng >> 24) % static_cast<uint32_t>(2 * amp + 1)) - amp;
}

// Walls bright above, a mid-grey floor with noise below the horizon.
Frame<32, 24> corridor_frame() {
  Frame<32, 24> f;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) f.at(x, y) = static_cast<uint8_t>((y < 12 ? 170 : 110) + noise(5));
  return f;
}

// A dark object standing on the floor whose base is at row `base` (inclusive), columns x0..x1.
void draw_object(Frame<32, 24>& f, int base, int x0, int x1) {
  for (int y = 8; y <= base; ++y)
    for (int x = x0; x <= x1; ++x) f.at(x, y) = static_cast<uint8_t>(40 + noise(3));
}

TEST(ObstacleCue, LearnsTheFloorAndStaysQuietOnIt) {
  Cue c;
  c.init(ObstacleCueConfig{});
  int detections = 0;
  for (int i = 0; i < 300; ++i) {
    const ObstacleCueOutput o = c.update(corridor_frame(), FloorTeacher::self);
    EXPECT_TRUE(o.valid);
    detections += o.detected ? 1 : 0;
    if (i > 0) {
      EXPECT_LT(o.kl_bits, 0.3f) << i;
    }
  }
  EXPECT_EQ(detections, 0);
}

TEST(ObstacleCue, DetectsAnObjectOnTheFloorWithItsDistance) {
  ObstacleCueConfig cfg;
  Cue c;
  c.init(cfg);
  for (int i = 0; i < 50; ++i) c.update(corridor_frame(), FloorTeacher::self);
  Frame<32, 24> f = corridor_frame();
  draw_object(f, 19, 10, 21);
  ObstacleCueOutput o = c.update(f, FloorTeacher::self);
  EXPECT_FALSE(o.detected) << "one frame is not enough (persist_frames = 2)";
  EXPECT_GT(o.kl_bits, cfg.kl_threshold_bits);
  f = corridor_frame();
  draw_object(f, 19, 10, 21);
  o = c.update(f, FloorTeacher::self);
  ASSERT_TRUE(o.detected);
  EXPECT_EQ(o.row, 19);
  // Flat floor: d = h f / (v - cy) at the row's lower edge, minus the camera's 0.10 m behind
  // the footprint's front; f = 16 / tan(28 deg).
  const float focal = 16.0f / std::tan(28.0f * 3.14159265f / 180.0f);
  EXPECT_NEAR(o.free_m, 0.45f * focal / (19.5f - 11.5f) - 0.10f, 1e-4f);
  EXPECT_NEAR(c.row_free_m(23), 0.45f * focal / 12.0f - 0.10f, 1e-4f);
  // The object closer: its base below the image, the bottom row occupied.
  f = corridor_frame();
  draw_object(f, 23, 8, 23);
  o = c.update(f, FloorTeacher::self);
  ASSERT_TRUE(o.detected);
  EXPECT_EQ(o.row, 23);
  EXPECT_LT(o.free_m, 1.1f);
}

TEST(ObstacleCue, ObstacleFramesAreNotLearned) {
  Cue c;
  c.init(ObstacleCueConfig{});
  for (int i = 0; i < 50; ++i) c.update(corridor_frame(), FloorTeacher::self);
  Frame<32, 24> f = corridor_frame();
  draw_object(f, 20, 12, 19);
  int detected = 0;
  for (int i = 0; i < 200; ++i) detected += c.update(f, FloorTeacher::self).detected ? 1 : 0;
  EXPECT_EQ(detected, 199) << "a standing obstacle stays detected";
  // Without permission to learn, even a changed floor is not adopted.
  Cue d;
  d.init(ObstacleCueConfig{});
  d.update(corridor_frame(), FloorTeacher::self);
  for (int i = 0; i < 100; ++i) d.update(f, FloorTeacher::outside_busy);
  EXPECT_TRUE(d.update(f, FloorTeacher::outside_busy).detected);
}

// A model learned from the wrong surface (the robot started facing a wall at 1 m: the whole
// region wall) finds every floor frame novel, so with self-teaching alone it never learns
// again; the sonars' word that the floor is free (outside_clear) brings it back.
TEST(ObstacleCue, AModelLearnedFromAWallRecoversWhenTheSonarsSeeTheFloorFree) {
  Frame<32, 24> wall;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) wall.at(x, y) = static_cast<uint8_t>(200 + noise(4));
  Cue selfish, taught;
  for (Cue* c : {&selfish, &taught}) {
    c->init(ObstacleCueConfig{});
    c->update(wall, FloorTeacher::self);
  }
  int self_detected = 0, taught_detected = 0;
  for (int i = 0; i < 100; ++i) {
    self_detected += selfish.update(corridor_frame(), FloorTeacher::self).detected ? 1 : 0;
    taught_detected += taught.update(corridor_frame(), FloorTeacher::outside_clear).detected ? 1 : 0;
  }
  EXPECT_EQ(self_detected, 99) << "self-teaching alone stays locked on the wall";
  EXPECT_LT(taught_detected, 50);
  EXPECT_FALSE(taught.update(corridor_frame(), FloorTeacher::outside_clear).detected);
  EXPECT_FALSE(taught.update(corridor_frame(), FloorTeacher::outside_busy).detected);
  // The region's far edge: the upper edge of its top row (row 16 at 32x24), 2.9 m ahead.
  const float focal = 16.0f / std::tan(28.0f * 3.14159265f / 180.0f);
  EXPECT_NEAR(taught.region_far_m(), 0.45f * focal / (15.5f - 11.5f) - 0.10f, 1e-4f);
}

TEST(ObstacleCue, SmallerFramesWork) {
  ObstacleCue<16, 12> c;
  c.init(ObstacleCueConfig{});
  Frame<16, 12> f;
  for (int i = 0; i < 10; ++i) {
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) f.at(x, y) = static_cast<uint8_t>(y < 6 ? 170 : 110);
    EXPECT_FALSE(c.update(f, FloorTeacher::self).detected);
  }
}

}  // namespace
}  // namespace lrnav
