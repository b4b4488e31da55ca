// SPDX-License-Identifier: MIT
// An in-process CAN bus with two simulated CiA 402 drives on it: a CanBus for CanBase that
// needs no kernel. Time comes from a hal::ManualClock (wait() advances it) or any Clock.
// Every frame on the bus is kept in a fixed ring for inspection (a software candump).
#pragma once

#include <array>
#include <cstddef>

#include "drivers/can/can_frame.h"
#include "drivers/can/sim_drive.h"
#include "hal/clock.h"

namespace lrnav::can {

class SimCanBus final : public CanBus, private FrameSink {
 public:
  SimCanBus(SimDrive& left, SimDrive& right, hal::Clock& clock, hal::ManualClock* manual = nullptr);
  Status open() override;
  void close() override { open_ = false; }
  Status send(const CanFrame& f) override;
  Result<bool> receive(CanFrame& f) override;
  void wait(int timeout_ms) override;
  const char* describe() const override { return "simcan"; }

  void set_bus_off(bool off) { bus_off_ = off; }  // every frame lost both ways
  // Power-cycles drive 0 (left) or 1 (right): boot-up message, configuration lost.
  void power_cycle(int side) { drives_[side]->power_on(clock_.now_us(), *this); }
  // Puts a drive into fault (with its EMCY frame).
  void fault(int side) { drives_[side]->inject_fault(clock_.now_us(), *this); }
  // A frame from a third node on the bus (fuzzing, other devices).
  void inject(const CanFrame& f) { put(f); }
  // Recent traffic, oldest first: host frames and drive frames interleaved in bus order.
  size_t traffic_size() const { return traffic_n_ < kTraffic ? traffic_n_ : kTraffic; }
  const CanFrame& traffic(size_t i) const;
  uint32_t frames_with_id(uint32_t id) const;  // over the whole run

 private:
  void put(const CanFrame& f) override;  // from the drives
  void record(const CanFrame& f);
  void advance();

  static constexpr size_t kQueue = 256, kTraffic = 512;
  SimDrive* drives_[2];
  hal::Clock& clock_;
  hal::ManualClock* manual_;
  bool open_ = false, powered_ = false, bus_off_ = false;
  std::array<CanFrame, kQueue> rx_{};
  size_t rx_head_ = 0, rx_n_ = 0;
  std::array<CanFrame, kTraffic> traffic_{};
  size_t traffic_n_ = 0;
  std::array<uint32_t, 0x800> id_counts_{};
};

}  // namespace lrnav::can
