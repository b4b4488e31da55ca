// SPDX-License-Identifier: MIT
// A simulated CANopen CiA 402 drive, written from the standards' description: NMT state
// machine with boot-up message and heartbeat producer (0x1017), expedited SDO download of
// the objects the base writes (others are aborted with 0x06020000 "object does not exist"),
// RPDO1/TPDO1 with the mapping checked, the CiA 402 device control state machine driven by
// the controlword, profile velocity mode with an acceleration limit, and scriptable faults
// (drive fault, silence, reboot, SDO abort). Pure logic with time as a parameter: frames in
// via on_frame(), frames out via the sink. SimCanBus (sim_bus.h) puts two on one bus.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/can/can_frame.h"
#include "drivers/can/canopen.h"

namespace lrnav::can {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void put(const CanFrame& f) = 0;
};

class SimDrive {
 public:
  explicit SimDrive(uint8_t node, double accel_counts_s2 = 200000.0);

  void power_on(int64_t now_us, FrameSink& out);  // boot-up message, pre-operational
  void on_frame(const CanFrame& f, int64_t now_us, FrameSink& out);
  void step(int64_t now_us, FrameSink& out);

  // Faults.
  void inject_fault(int64_t now_us, FrameSink& out);  // -> fault, with an EMCY
  void set_silent(bool s) { silent_ = s; }            // sends nothing, hears nothing
  void set_abort_index(uint16_t index) { abort_index_ = index; }

  uint8_t node() const { return node_; }
  NmtState nmt_state() const { return nmt_; }
  DriveState state() const { return ds_; }
  int8_t mode() const { return mode_; }
  int32_t target_velocity() const { return target_; }
  int32_t velocity() const { return static_cast<int32_t>(velocity_); }
  uint16_t heartbeat_ms() const { return heartbeat_ms_; }
  uint32_t rpdos() const { return rpdos_; }
  uint32_t sdo_writes() const { return sdo_writes_; }
  bool mapping_ok() const;

 private:
  void apply_controlword(uint16_t cw);
  void sdo(const CanFrame& f, FrameSink& out);

  uint8_t node_;
  double accel_;
  bool silent_ = false;
  uint16_t abort_index_ = 0;
  NmtState nmt_ = NmtState::boot_up;
  DriveState ds_ = DriveState::not_ready;
  int8_t mode_ = 0;
  uint16_t heartbeat_ms_ = 0;
  uint16_t last_cw_ = 0;
  int32_t target_ = 0;
  double velocity_ = 0.0;
  int64_t last_step_us_ = -1;
  int64_t next_heartbeat_us_ = 0;
  int64_t next_tpdo_us_ = 0;
  uint32_t rpdo_cob_ = 0, tpdo_cob_ = 0;  // 0x1400:1 / 0x1800:1 (bit 31 = disabled)
  uint8_t tpdo_type_ = 0;
  uint16_t tpdo_event_ms_ = 0;
  std::array<uint32_t, 2> rpdo_map_{};
  std::array<uint32_t, 2> tpdo_map_{};
  uint8_t rpdo_map_n_ = 0, tpdo_map_n_ = 0;
  uint32_t rpdos_ = 0, sdo_writes_ = 0;
};

}  // namespace lrnav::can
