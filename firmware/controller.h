// SPDX-License-Identifier: MIT
// The controller shared by `lrnav sim` and `lrnav run`: the cooperative scheduler's task table
// (camera + perception, explorer, motion watchdog, base I/O, statistics), wired to the HAL
// only (hal::Camera, hal::Base, hal::Clock, hal::Log) and to a PerceptionStage.
//
// Loop (the caller owns it):
//   Controller c(camera, base, clock, log, perception);
//   if (!c.init(cfg) || !c.start()) ...;
//   while (running) { c.tick(); use(c.telemetry()); clock.sleep_until_us(c.next_tick_us()); }
//   c.stop();
//
// Safety: the motion watchdog (never skipped by the scheduler) is the only task that sends a
// velocity command to the base. It sends zero while any of these faults holds: no perception
// output (no frame processed) for longer than perception_timeout_us, no camera frame for
// longer than camera_stall_us (or the camera reports stalled/lost/failed), the base link lost
// or the motors disabled, or no base packet for longer than base_timeout_us. No *valid*
// perception (frames arrive but carry no corridor estimate, e.g. facing a wall) for longer
// than perception_timeout_us forces the translational velocity to zero; rotation in place at
// most invalid_turn_dps stays allowed so the explorer can turn to find the corridor, for at
// most invalid_rotate_max_s, then everything stops. Reversing at most invalid_reverse_mps
// stays allowed too: a robot pressed against a wall sees no corridor, and backing off the way
// it came is how it gets free (the explorer's back_off state); forward motion stays blocked. With the default timeouts and a 30 Hz
// tick the zero command goes out within 150 ms + one tick (< 200 ms) of the fault.
//
// Protective layer (core/safety_layer.h, docs/safety.md): the watchdog's command then passes
// through SafetyLayer::filter() with the base's sonar ring (read by the base task) and the
// vision obstacle cue (core/obstacle_cue.h, computed on every frame by the camera task); the
// base receives the layer's output and nothing else. Every change of the layer's action is
// logged with its reason and counted; a stop lasting safety.blocked_after_us sets the
// explorer's Input::path_blocked. A base without sonars (sonar_count() == 0) leaves the
// vision cue alone, which start() says in the log.
// No heap use after start().
#pragma once

#include <array>
#include <cstdint>

#include "core/explorer.h"
#include "core/obstacle_cue.h"
#include "core/safety_layer.h"
#include "core/scheduler.h"
#include "core/status.h"
#include "firmware/perception_stage.h"
#include "hal/base.h"
#include "hal/camera.h"
#include "hal/clock.h"
#include "hal/log.h"

namespace lrnav::fw {

struct ControllerConfig {
  float frame_rate_hz = 30.0f;          // camera/perception, explorer and watchdog rate
  float base_rate_hz = 30.0f;           // base I/O
  float stats_period_s = 10.0f;         // scheduler statistics to the log (debug level)
  uint32_t tick_budget_us = 30000;      // work per tick
  uint32_t camera_budget_us = 8000;     // frame wait + perception
  uint32_t explorer_budget_us = 500;
  uint32_t watchdog_budget_us = 200;
  uint32_t base_budget_us = 3000;
  uint32_t stats_budget_us = 1000;
  int32_t camera_wait_ms = 0;           // next_frame timeout inside the camera task
  int64_t perception_timeout_us = 150000;
  int64_t camera_stall_us = 150000;
  int64_t base_timeout_us = 150000;     // no packet from the base for this long: link lost
  float invalid_turn_dps = 60.0f;       // rotation allowed while perception is invalid
  float invalid_rotate_max_s = 120.0f;  // ... for at most this long, then a full stop
  float invalid_reverse_mps = 0.10f;    // reversing allowed while perception is invalid (back-off)
  bool require_base_rx = true;          // false for bases that report no last_rx_us
  // Battery: below battery_low_v the robot stops (a sagging lead-acid battery browns out the
  // motor controller under load); it moves again above battery_ok_v (charged or swapped).
  // 0 V reported = unknown, ignored. Pioneer 3-AT: 12 V nominal, ARCOS warns at 11.5 V.
  float battery_low_v = 11.0f;
  float battery_ok_v = 11.5f;
  explore::ExplorerConfig explorer{};
  lrnav::SafetyConfig safety{};         // require_sonar is set from the base at start()
  // Clearance (m, from the circle the footprint's corners sweep to the nearest sonar echo)
  // the explorer needs to start a side probe's turns in place (explore::Input::room_to_rotate;
  // issue 4's 0.15 m minimum clearance plus 0.02 m for the echo's position in its cone).
  float rotate_room_m = 0.17f;
  ObstacleCueConfig cue{};
  // The cue's floor model learns while the sonars see the straight path free this far beyond
  // the far edge of the cue's image region (the region is then floor).
  float cue_learn_margin_m = 0.20f;
  bool vision_cue = true;               // false: sonars only
};

// Checks every field; Errc::invalid_argument with *why naming the field.
Status validate(const ControllerConfig& c, const char** why);

// Faults the motion watchdog acts on (bit mask).
enum Fault : uint8_t {
  fault_none = 0,
  fault_perception_stale = 1u << 0,  // no valid perception within perception_timeout_us
  fault_camera_stall = 1u << 1,      // no frame within camera_stall_us, or camera not streaming
  fault_base_lost = 1u << 2,         // base not enabled, or silent for base_timeout_us
  fault_base_stall = 1u << 3,        // stall or bumper bits: no forward command; the explorer backs off
  fault_perception_invalid = 1u << 4,// frames but no valid perception: no translation
  fault_battery_low = 1u << 5,       // battery below battery_low_v (until above battery_ok_v)
};
const char* fault_name(uint8_t single_bit);

inline constexpr int kTelemetryTransitions = 8;

// What happened in the last tick (for `lrnav sim --log` and the flight recorder).
struct Telemetry {
  int64_t t_us = 0;
  uint32_t tick = 0;
  explore::State state = explore::State::startup;
  explore::Reason reason = explore::Reason::none;   // reason of the last transition
  explore::Command explorer_cmd{};                  // what the explorer asked for
  explore::Command cmd{};                           // what was sent to the base
  bool motion_allowed = false;                      // watchdog gate open (any motion)
  bool translation_allowed = false;                 // forward/backward motion allowed
  uint8_t faults = fault_none;
  int64_t fault_since_us = -1;                      // when the current gated stretch began
  bool new_frame = false;                           // a frame was processed this tick
  uint32_t frames = 0;                              // frames processed so far
  uint32_t camera_timeouts = 0;
  PerceptionSample perception{};                    // the latest sample
  int64_t perception_t_us = 0;                      // its capture time
  hal::Odometry odom{};
  std::array<explore::Transition, kTelemetryTransitions> transitions{};
  int n_transitions = 0;                            // transitions in this tick
  // Protective layer.
  SafetyOutput safety{};                            // the layer's verdict on this tick's command
  ObstacleCueOutput cue{};                          // the vision cue on the latest frame
  bool path_blocked = false;                        // told to the explorer
  int safety_events = 0;                            // layer action changes in this tick
  uint32_t protective_stops = 0;                    // so far
  uint32_t interventions = 0;                       // so far (slow, stop, hold)
  int n_sonars = 0;                                 // transducers the base reports
};

using NavObstacleCue = ObstacleCue<NavFrame::kWidth, NavFrame::kHeight>;

class Controller {
 public:
  // cpu: the clock that measures task work; defaults to `clock`. In simulation the control
  // clock is simulated time and cpu is the host's monotonic clock.
  Controller(hal::Camera& camera, hal::Base& base, hal::Clock& clock, hal::Log& log,
             PerceptionStage& perception, const hal::Clock* cpu = nullptr);
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  Status init(const ControllerConfig& cfg);   // validates and builds the task table
  Status start();                             // camera start, base open, motors on
  void tick();                                // one scheduler tick at clock.now_us()
  void tick_at(int64_t now_us);               // the same at a given control time
  [[nodiscard]] int64_t next_tick_us() const; // when the next task falls due
  void stop();                                // zero velocity, motors off, close

  [[nodiscard]] const Telemetry& telemetry() const { return tel_; }
  [[nodiscard]] const sched::Scheduler& scheduler() const { return sched_; }
  [[nodiscard]] const explore::Explorer& explorer() const { return explorer_; }
  [[nodiscard]] const SafetyLayer& safety() const { return safety_; }
  [[nodiscard]] const ControllerConfig& config() const { return cfg_; }
  // Logs the scheduler's per-task statistics (one line per task) at the given level.
  void log_stats(hal::LogLevel level);

 private:
  class CpuTime final : public sched::TimeSource {
   public:
    explicit CpuTime(const hal::Clock& c) : c_(c) {}
    int64_t now_us() const override { return c_.now_us(); }
   private:
    const hal::Clock& c_;
  };

  static void task_camera(void* self, int64_t now_us);
  static void task_explorer(void* self, int64_t now_us);
  static void task_watchdog(void* self, int64_t now_us);
  static void task_base(void* self, int64_t now_us);
  static void task_stats(void* self, int64_t now_us);
  void run_camera(int64_t now_us);
  void run_explorer(int64_t now_us);
  void run_watchdog(int64_t now_us);
  void run_base(int64_t now_us);
  void run_stats(int64_t now_us);
  // The sonar ring's latest readings as the safety layer's input at now_us (no command, no
  // vision, no odometry): for its queries (room to rotate, free floor ahead).
  SafetyInput sonar_input(int64_t now_us) const;
  void add_odometry(SafetyInput& si) const;
  // explore::PathFreeFn for the explorer's wall guard: the layer's sonar-only free distance
  // along a command, from the readings now (-1 without sonars).
  static float path_free_hook(void* self, float v_mps, float w_radps);
  int64_t explorer_now_us_ = 0;

  hal::Camera& camera_;
  hal::Base& base_;
  hal::Clock& clock_;
  hal::Log& log_;
  PerceptionStage& perception_;
  CpuTime cpu_;
  ControllerConfig cfg_{};
  sched::Scheduler sched_{};
  explore::Explorer explorer_{};
  SafetyLayer safety_{};
  NavObstacleCue cue_{};
  std::array<SafetySonar, kSafetyMaxSonars> sonar_{};
  int n_sonars_ = 0;
  int64_t last_cue_us_ = -1;          // control time of the latest cue output
  Telemetry tel_{};
  hal::CapturedFrame frame_{};
  int64_t last_frame_us_ = -1;        // control time of the last frame
  int64_t last_valid_us_ = -1;        // control time of the last valid perception
  int64_t last_output_us_ = -1;       // control time of the last perception output
  int64_t started_us_ = 0;
  uint8_t prev_faults_ = 0;
  bool started_ = false;
  bool initialised_ = false;
};

}  // namespace lrnav::fw
