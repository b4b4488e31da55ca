// SPDX-License-Identifier: MIT
// What `lrnav run` writes into the flight recorder (drivers/os/flight_recorder.h): one tick
// record per control tick (estimates, command, odometry, explorer state, flags, faults),
// events for explorer transitions, watchdog faults, base and camera state changes, start
// and stop, and the scheduler's task statistics when asked. A recorder that is not open
// makes every call a no-op. No heap: each call encodes one 64-byte record.
//
// Event codes (FlightEvent::code; docs/run.md):
//   1 started          2 stopping (arg: signal number)   3 transition (arg: explore::Reason)
//   4 fault raised (arg: fault bit)   5 fault cleared (arg: fault bit)
//   6 base state (arg: hal::BaseState)   7 camera state (arg: hal::CameraState)
#pragma once

#include <cstdint>

#include "drivers/os/flight_recorder.h"
#include "firmware/controller.h"
#include "hal/base.h"
#include "hal/camera.h"

namespace lrnav::fw {

enum class RunEvent : uint16_t {
  started = 1,
  stopping = 2,
  transition = 3,
  fault_raised = 4,
  fault_cleared = 5,
  base_state = 6,
  camera_state = 7,
};

class RunRecorder {
 public:
  explicit RunRecorder(os::FlightRecorder& rec) : rec_(rec) {}

  // The tick record, then events for whatever changed since the last call.
  void on_tick(const Telemetry& t, const hal::BaseStatus& base, const hal::CameraStatus& camera);
  void event(RunEvent code, uint16_t arg, int64_t t_us, uint8_t state, const char* text);
  // One task_stats record per scheduler task, and one named "tick" for the whole tick.
  void task_stats(const sched::Scheduler& s, int64_t t_us, uint8_t state);
  uint32_t failures() const { return failures_; }

 private:
  void append(FlightRecord& r);

  os::FlightRecorder& rec_;
  uint8_t faults_ = 0;
  hal::BaseState base_ = hal::BaseState::disconnected;
  hal::CameraState camera_ = hal::CameraState::closed;
  bool first_ = true;
  uint32_t failures_ = 0;
};

// Flags of a tick record from the telemetry and the base's status.
uint8_t flight_flags(const Telemetry& t, const hal::BaseStatus& base);

}  // namespace lrnav::fw
