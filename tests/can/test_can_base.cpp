// SPDX-License-Identifier: MIT
// CanBase against two simulated CiA 402 drives on the in-process bus, on a manual clock:
// configuration, NMT, the enable sequence, wheel targets and odometry, and each fault
// (heartbeat loss, silence, drive fault, reboot, SDO abort, bus off, fuzzed frames).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "drivers/can/can_base.h"
#include "drivers/can/sim_bus.h"

namespace lrnav::can {
namespace {

class CanBaseTest : public ::testing::Test {
 protected:
  CanBaseTest() : left_(1), right_(2) {
    clock_.set_us(1000000);
    auto bus = std::make_unique<SimCanBus>(left_, right_, clock_, &clock_);
    bus_ = bus.get();
    cfg_.max_speed_mps = 0.5f;
    cfg_.max_turn_radps = 1.0f;
    base_ = std::make_unique<CanBase>(cfg_, log_, std::move(bus), &clock_);
  }

  // Advances the manual clock in 5 ms ticks, calling update(); stops early when pred holds.
  template <class P>
  bool run(int ms, P pred) {
    for (int t = 0; t < ms; t += 5) {
      clock_.advance_us(5000);
      base_->update(clock_.now_us());
      if (pred()) return true;
    }
    return pred();
  }
  void run(int ms) {
    run(ms, [] { return false; });
  }
  void open_and_enable() {
    ASSERT_TRUE(base_->open().ok());
    ASSERT_TRUE(base_->enable_motors(true).ok());
    ASSERT_TRUE(run(500, [&] { return base_->status().state == hal::BaseState::enabled; }))
        << hal::base_state_name(base_->status().state);
  }

  hal::ManualClock clock_;
  hal::NullLog log_;
  SimDrive left_, right_;
  SimCanBus* bus_ = nullptr;
  CanBaseConfig cfg_;
  std::unique_ptr<CanBase> base_;
};

TEST_F(CanBaseTest, OpenConfiguresBothDrivesAndSwitchesOn) {
  ASSERT_TRUE(base_->open().ok());
  for (SimDrive* d : {&left_, &right_}) {
    EXPECT_TRUE(d->mapping_ok());
    EXPECT_EQ(d->mode(), kProfileVelocityMode);
    EXPECT_EQ(d->heartbeat_ms(), 100);
    EXPECT_EQ(d->nmt_state(), NmtState::operational);
  }
  run(100);
  EXPECT_EQ(left_.state(), DriveState::switched_on);
  EXPECT_EQ(right_.state(), DriveState::switched_on);
  EXPECT_EQ(base_->status().state, hal::BaseState::connected);
  EXPECT_FALSE(base_->status().motors_enabled);
  EXPECT_EQ(bus_->frames_with_id(0x000), 4u);  // pre-operational and start, per drive
  EXPECT_STREQ(base_->info().robot_class.data(), "CiA402");
}

TEST_F(CanBaseTest, ControlwordSequenceIsSixSevenFifteen) {
  ASSERT_TRUE(base_->open().ok());
  ASSERT_TRUE(base_->enable_motors(true).ok());
  run(200);
  // The controlwords the left drive received, in order, without repeats.
  std::vector<uint16_t> seen;
  for (size_t i = 0; i < bus_->traffic_size(); ++i) {
    const CanFrame& f = bus_->traffic(i);
    uint16_t cw;
    int32_t v;
    if (f.id == 0x201 && decode_rpdo1(f, cw, v) && (seen.empty() || seen.back() != cw)) seen.push_back(cw);
  }
  EXPECT_EQ(seen, (std::vector<uint16_t>{6, 7, 15}));
  EXPECT_EQ(base_->status().state, hal::BaseState::enabled);
}

TEST_F(CanBaseTest, NoMotionBeforeEnabledAndCommandsClamped) {
  ASSERT_TRUE(base_->open().ok());
  EXPECT_EQ(base_->command_velocity(0.3f, 0.0f).code, Errc::bad_state);
  run(100);
  EXPECT_EQ(left_.target_velocity(), 0);
  ASSERT_TRUE(base_->enable_motors(true).ok());
  EXPECT_EQ(base_->command_velocity(0.3f, 0.0f).code, Errc::bad_state);  // not confirmed yet
  ASSERT_TRUE(run(200, [&] { return base_->status().state == hal::BaseState::enabled; }));
  ASSERT_TRUE(base_->command_velocity(5.0f, 0.0f).ok());
  run(50);
  const int32_t want = base_->to_counts(0.5, false);
  EXPECT_EQ(right_.target_velocity(), want);
  EXPECT_EQ(left_.target_velocity(), -want) << "left motor is mounted mirrored";
  EXPECT_EQ(base_->command_velocity(NAN, 0.0f).code, Errc::invalid_argument);
}

TEST_F(CanBaseTest, OdometryFollowsTheWheels) {
  open_and_enable();
  ASSERT_TRUE(base_->command_velocity(0.4f, 0.0f).ok());
  run(2000);
  ASSERT_TRUE(base_->command_velocity(0.0f, 0.0f).ok());
  run(500);
  EXPECT_NEAR(base_->odometry().x_m, 0.8, 0.03);
  EXPECT_NEAR(base_->odometry().y_m, 0.0, 1e-6);
  // Turn left (CCW): right wheel forward, left wheel backward.
  ASSERT_TRUE(base_->command_velocity(0.0f, 0.5f).ok());
  run(100);
  EXPECT_GT(right_.target_velocity(), 0);
  EXPECT_GT(left_.target_velocity(), 0) << "mirrored left motor turning backwards";
  run(1900);
  EXPECT_NEAR(base_->odometry().theta_rad, 1.0, 0.05);
  EXPECT_NEAR(base_->odometry().w_radps, 0.5f, 0.01f);
}

TEST_F(CanBaseTest, SilentDriveIsLostWithin200msAndBothWheelsStop) {
  open_and_enable();
  ASSERT_TRUE(base_->command_velocity(0.3f, 0.0f).ok());
  run(300);
  ASSERT_NE(left_.target_velocity(), 0);
  right_.set_silent(true);
  int waited = 0;
  ASSERT_TRUE(run(400, [&] {
    waited += 5;
    return base_->status().state == hal::BaseState::lost;
  }));
  EXPECT_LE(waited, 200);
  run(25);
  EXPECT_EQ(left_.target_velocity(), 0);
  EXPECT_EQ(base_->command_velocity(0.3f, 0.0f).code, Errc::disconnected);
  // The drive comes back (it rebooted): configured again, enabled again, velocity zero.
  right_.set_silent(false);
  bus_->power_cycle(1);
  ASSERT_TRUE(run(3000, [&] { return base_->status().state == hal::BaseState::enabled; }))
      << drive_step_name(base_->drive_step(1));
  EXPECT_EQ(left_.target_velocity(), 0);
  EXPECT_TRUE(right_.mapping_ok());
  ASSERT_TRUE(base_->command_velocity(0.2f, 0.0f).ok());
  run(50);
  EXPECT_NE(right_.target_velocity(), 0);
  EXPECT_GE(base_->status().failures, 1u);
}

TEST_F(CanBaseTest, HeartbeatTimeoutAloneIsDetected) {
  cfg_.status_timeout_ms = 100000;  // only the heartbeat consumer can notice
  base_ = std::make_unique<CanBase>(cfg_, log_, std::make_unique<SimCanBus>(left_, right_, clock_, &clock_), &clock_);
  open_and_enable();
  left_.set_silent(true);
  int waited = 0;
  ASSERT_TRUE(run(1000, [&] {
    waited += 5;
    return base_->status().state == hal::BaseState::lost;
  }));
  EXPECT_GE(waited, 200);
  EXPECT_LE(waited, 420);  // 300 ms consumer time plus up to one heartbeat period
}

TEST_F(CanBaseTest, RebootedDriveIsReconfigured) {
  open_and_enable();
  const uint32_t writes = left_.sdo_writes();
  bus_->power_cycle(0);
  run(10);
  EXPECT_EQ(base_->status().state, hal::BaseState::lost);
  ASSERT_TRUE(run(3000, [&] { return base_->status().state == hal::BaseState::enabled; }));
  EXPECT_EQ(left_.sdo_writes(), writes + kConfigWrites);
}

TEST_F(CanBaseTest, DriveFaultIsResetAndOperationResumes) {
  open_and_enable();
  ASSERT_TRUE(base_->command_velocity(0.2f, 0.0f).ok());
  run(100);
  bus_->fault(1);
  ASSERT_TRUE(run(100, [&] { return base_->status().state == hal::BaseState::fault; }));
  EXPECT_EQ(left_.target_velocity(), 0) << "the other wheel must stop while one drive is in fault";
  ASSERT_TRUE(run(2000, [&] { return base_->status().state == hal::BaseState::enabled; }));
  EXPECT_GE(base_->fault_resets(), 1u);
  EXPECT_EQ(right_.state(), DriveState::operation_enabled);
}

TEST_F(CanBaseTest, SdoAbortFailsTheDriveAndIsRetried) {
  right_.set_abort_index(0x1A00);
  cfg_.connect_timeout_ms = 1500;
  base_ = std::make_unique<CanBase>(cfg_, log_, std::make_unique<SimCanBus>(left_, right_, clock_, &clock_), &clock_);
  EXPECT_EQ(base_->open().code, Errc::timeout);
  EXPECT_GE(base_->status().failures, 2u);
  right_.set_abort_index(0);
  ASSERT_TRUE(base_->open().ok());
}

TEST_F(CanBaseTest, BusOffIsLostAndRecovers) {
  open_and_enable();
  bus_->set_bus_off(true);
  ASSERT_TRUE(run(200, [&] { return base_->status().state == hal::BaseState::lost; }));
  bus_->set_bus_off(false);
  ASSERT_TRUE(run(3000, [&] { return base_->status().state == hal::BaseState::enabled; }));
}

TEST_F(CanBaseTest, DisableAndCloseStopTheDrives) {
  open_and_enable();
  ASSERT_TRUE(base_->command_velocity(0.2f, 0.0f).ok());
  run(100);
  ASSERT_TRUE(base_->enable_motors(false).ok());
  run(100);
  EXPECT_EQ(left_.state(), DriveState::switched_on);
  EXPECT_EQ(left_.target_velocity(), 0);
  EXPECT_EQ(base_->status().state, hal::BaseState::connected);
  base_->close();
  EXPECT_EQ(right_.state(), DriveState::ready_to_switch_on);
  EXPECT_EQ(right_.nmt_state(), NmtState::pre_operational);
  EXPECT_EQ(base_->status().state, hal::BaseState::disconnected);
}

TEST_F(CanBaseTest, FuzzedFramesLeaveItRunning) {
  open_and_enable();
  std::mt19937 rng(3);
  for (int i = 0; i < 20000; ++i) {
    CanFrame f;
    // Random frames from unrelated ids and malformed frames on the drives' own ids.
    static const uint32_t ids[] = {0x000, 0x081, 0x181, 0x182, 0x581, 0x582, 0x701, 0x702, 0x123, 0x7FF};
    f.id = rng() % 2 ? ids[rng() % 10] : rng() % 0x800;
    if (f.id == 0x701 || f.id == 0x702 || f.id == 0x181 || f.id == 0x182) f.id = 0x300 + rng() % 0x80;  // keep liveness frames genuine
    f.len = static_cast<uint8_t>(rng() % 9);
    for (auto& b : f.data) b = static_cast<uint8_t>(rng());
    bus_->inject(f);
    if (i % 50 == 0) {
      clock_.advance_us(5000);
      base_->update(clock_.now_us());
    }
  }
  run(200);
  EXPECT_EQ(base_->status().state, hal::BaseState::enabled);
  ASSERT_TRUE(base_->command_velocity(0.1f, 0.0f).ok());
}

}  // namespace
}  // namespace lrnav::can
