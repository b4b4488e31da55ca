// SPDX-License-Identifier: MIT
// hal::Base for a differential base driven by two CANopen CiA 402 drives (left and right
// node ids) over a CanBus (issue 6). Per drive (DriveStep): configuring (expedited SDO
// writes: profile velocity mode 0x6060 = 3, heartbeat producer 0x1017, RPDO1 = controlword
// + target velocity 0x60FF, TPDO1 = statusword + velocity actual 0x606C; each write
// acknowledged, retried on timeout) -> starting (NMT start, wait for the operational
// heartbeat) -> switching_on (controlword 6 then 7 as the statusword allows) -> ready
// (15 when the motors are to be enabled, 7 when not; fault reset on a fault). A missing
// heartbeat (timeout), a boot-up message or an SDO abort -> lost: both wheels are commanded
// to zero at once and the drive is configured again after a back-off. The object mapping
// is documented in docs/hardware-base.md. No heap after construction.
#pragma once

#include <cstdint>
#include <memory>

#include "drivers/can/can_frame.h"
#include "drivers/can/canopen.h"
#include "hal/base.h"
#include "hal/clock.h"
#include "hal/log.h"

namespace lrnav::can {

struct CanBaseConfig {
  uint8_t left_node = 1;
  uint8_t right_node = 2;
  int heartbeat_timeout_ms = 300;
  int status_timeout_ms = 100;   // no TPDO for this long once running -> lost (zero velocity)
  int heartbeat_period_ms = 100;
  int sdo_timeout_ms = 100;
  int sdo_retries = 3;
  int start_timeout_ms = 1000;   // NMT start -> operational heartbeat
  int tpdo_event_ms = 20;        // drive -> host status period
  int rpdo_period_ms = 20;       // host -> drive command period
  int fault_reset_ms = 500;      // between fault reset attempts
  int reconnect_backoff_ms = 500;
  int connect_timeout_ms = 5000;
  double wheel_radius_m = 0.1075;
  double track_m = 0.4;
  double counts_per_rev = 40000.0;  // drive velocity units per wheel revolution
  bool left_inverted = true;
  bool right_inverted = false;
  float max_speed_mps = 0.5f;
  float max_turn_radps = 1.0f;
};

enum class DriveStep : uint8_t { idle, configuring, starting, switching_on, ready, lost };
const char* drive_step_name(DriveStep s);

class CanBase final : public hal::Base {
 public:
  // clock: the time base of open() (nullptr = CLOCK_MONOTONIC); update() takes the same.
  CanBase(const CanBaseConfig& cfg, hal::Log& log, std::unique_ptr<CanBus> bus, hal::Clock* clock = nullptr);
  ~CanBase() override;
  CanBase(const CanBase&) = delete;
  CanBase& operator=(const CanBase&) = delete;

  Status open() override;
  void close() override;
  Status enable_motors(bool on) override;
  Status command_velocity(float v_mps, float w_radps) override;
  Status update(int64_t now_us) override;
  hal::Odometry odometry() const override { return odom_; }
  hal::BaseStatus status() const override;
  hal::BaseInfo info() const override;

  DriveStep drive_step(int side) const { return drives_[side].step; }
  DriveState drive_state(int side) const { return drives_[side].ds; }
  uint32_t fault_resets() const { return drives_[0].fault_resets + drives_[1].fault_resets; }
  int32_t target_counts(int side) const { return drives_[side].target; }
  uint16_t controlword(int side) const { return drives_[side].controlword; }

  // Wheel speed (m/s) <-> drive velocity units, with the mounting sign.
  int32_t to_counts(double wheel_mps, bool inverted) const;
  double to_mps(int32_t counts, bool inverted) const;

 private:
  struct Drive {
    uint8_t node = 0;
    bool inverted = false;
    DriveStep step = DriveStep::idle;
    int64_t step_since_us = 0;
    SdoWrite seq[kConfigWrites]{};
    int sdo_index = 0;
    int sdo_tries = 0;
    int64_t sdo_deadline_us = 0;
    bool heartbeat_seen = false;
    int64_t last_heartbeat_us = 0;
    bool have_status = false;
    DriveState ds = DriveState::unknown;
    int32_t velocity = 0;
    int64_t last_tpdo_us = 0;
    uint16_t controlword = kCwShutdown;
    int32_t target = 0;
    int64_t last_fault_reset_us = -1000000000;
    uint32_t fault_resets = 0;
    uint32_t emcys = 0;
  };

  void start_drive(Drive& d, int64_t now);
  void drive_lost(Drive& d, int64_t now, const char* why);
  void on_frame(const CanFrame& f, int64_t now);
  void step_drive(Drive& d, int64_t now);
  void send_sdo(Drive& d, int64_t now);
  void choose_controlword(Drive& d, int64_t now);
  bool both_enabled() const;
  int64_t clock_now() const;

  CanBaseConfig cfg_;
  hal::Log& log_;
  std::unique_ptr<CanBus> bus_;
  hal::Clock* clock_;
  bool open_ = false;
  Drive drives_[2];
  bool want_enabled_ = false;
  float cmd_v_ = 0.0f, cmd_w_ = 0.0f;
  int64_t last_rpdo_us_ = 0;
  int64_t last_now_us_ = 0;
  int64_t last_odom_us_ = 0;
  hal::Odometry odom_{};
  uint32_t failures_ = 0;
  uint32_t bad_frames_ = 0;
};

}  // namespace lrnav::can
