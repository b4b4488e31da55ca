// SPDX-License-Identifier: MIT
// The simulated camera on a manual clock: frame period, timeouts, dropped frames, and frames
// rendered at the base's pose at capture time.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/sim_camera.h"

namespace lrnav::sim {
namespace {

struct Rig {
  World world;
  WallMap map;
  Renderer renderer;
  hal::ManualClock clock;
  std::unique_ptr<SimBase> base;
  std::unique_ptr<SimCamera> cam;
  Rig() {
    world.corridors = {Rect{-1, 0, 1, 30}};
    world.start = {0, 1, 0};
    map.build(world.corridors);
    renderer.init(world, map, CameraModel{}, RenderOptions{});
    base = std::make_unique<SimBase>(map, world.start);
    cam = std::make_unique<SimCamera>(renderer, *base, clock, 30.0);
    (void)base->open();
    (void)base->enable_motors(true);
    (void)base->update(0);
    (void)cam->start();
  }
};

TEST(SimCamera, DeliversFramesAtItsRateOnTheClock) {
  Rig r;
  hal::CapturedFrame f;
  ASSERT_TRUE(r.cam->next_frame(f, 100).ok());
  EXPECT_EQ(f.t_us, 0);
  EXPECT_EQ(f.sequence, 0u);
  ASSERT_TRUE(r.cam->next_frame(f, 100).ok());
  EXPECT_EQ(f.t_us, 33333);
  EXPECT_EQ(r.clock.now_us(), 33333) << "waiting for a frame moves the manual clock to it";
  EXPECT_EQ(r.cam->status().frames, 2u);
  EXPECT_EQ(r.cam->status().state, hal::CameraState::streaming);
}

TEST(SimCamera, TimeoutWhenTheNextFrameIsLater) {
  Rig r;
  hal::CapturedFrame f;
  ASSERT_TRUE(r.cam->next_frame(f, 0).ok());
  EXPECT_EQ(r.cam->next_frame(f, 10).code, Errc::timeout);
  EXPECT_EQ(r.clock.now_us(), 10000);
  EXPECT_EQ(r.cam->status().stalls, 1u);
  EXPECT_TRUE(r.cam->next_frame(f, 50).ok());
}

TEST(SimCamera, LateReadersLoseFrames) {
  Rig r;
  hal::CapturedFrame f;
  ASSERT_TRUE(r.cam->next_frame(f, 0).ok());
  r.clock.advance_us(100000);  // 3 frame periods
  ASSERT_TRUE(r.cam->next_frame(f, 0).ok());
  EXPECT_EQ(f.sequence, 3u) << "sequence gap = dropped frames";
  EXPECT_EQ(f.t_us, 99999);
}

TEST(SimCamera, FramesFollowTheBase) {
  Rig r;
  hal::CapturedFrame a, b;
  ASSERT_TRUE(r.cam->next_frame(a, 0).ok());
  for (int i = 0; i < 45; ++i) {
    (void)r.base->command_velocity(0.0f, -1.0f);  // turning right
    ASSERT_TRUE(r.cam->next_frame(b, 100).ok());
    (void)r.base->update(r.clock.now_us());
  }
  EXPECT_GT(r.base->truth().yaw_deg, 30.0);
  EXPECT_NE(a.frame.px, b.frame.px);
  // The recorder's view: the last frame and the true camera pose 0.15 m ahead of the centre.
  EXPECT_EQ(r.cam->last_frame().frame.px, b.frame.px);
  EXPECT_EQ(r.cam->last_frame().sequence, b.sequence);
  const Pose& cp = r.cam->last_camera_pose();
  EXPECT_NEAR(std::hypot(cp.x_m - r.base->truth().x_m, cp.z_m - r.base->truth().z_m), 0.15, 0.02);
}

TEST(SimCamera, NotStartedIsAnError) {
  Rig r;
  r.cam->stop();
  hal::CapturedFrame f;
  EXPECT_EQ(r.cam->next_frame(f, 10).code, Errc::bad_state);
}

}  // namespace
}  // namespace lrnav::sim
