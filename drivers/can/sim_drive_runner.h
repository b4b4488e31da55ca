// SPDX-License-Identifier: MIT
// Puts simulated CiA 402 drives on a real CAN bus (SocketCAN, e.g. vcan0): frames from the
// bus go to the drives, their answers and periodic frames (heartbeat, TPDO) go out on the
// bus. Used by the VM tests and by anyone who wants to point a CANopen tool at a simulated
// base. Time is a parameter; call poll() every few milliseconds.
#pragma once

#include <cstdint>

#include "drivers/can/can_frame.h"
#include "drivers/can/sim_drive.h"

namespace lrnav::can {

class SimDriveRunner final : private FrameSink {
 public:
  SimDriveRunner(CanBus& bus, SimDrive& left, SimDrive& right) : bus_(bus), drives_{&left, &right} {}
  // Opens the bus and powers the drives on (boot-up messages).
  Status start(int64_t now_us);
  // Delivers every waiting frame to the drives, then steps them to now_us.
  Status poll(int64_t now_us);
  // Scripted faults whose frames go out on the bus: a reboot (boot-up message) and a drive
  // fault (EMCY). side 0 = left, 1 = right.
  void power_cycle(int side, int64_t now_us) { drives_[side]->power_on(now_us, *this); }
  void fault(int side, int64_t now_us) { drives_[side]->inject_fault(now_us, *this); }
  uint32_t frames_in() const { return in_; }
  uint32_t frames_out() const { return out_; }
  uint32_t send_errors() const { return send_errors_; }

 private:
  void put(const CanFrame& f) override;
  CanBus& bus_;
  SimDrive* drives_[2];
  uint32_t in_ = 0, out_ = 0, send_errors_ = 0;
};

}  // namespace lrnav::can
