// SPDX-License-Identifier: MIT
#include "firmware/run_recorder.h"

#include <cstdio>
#include <cstring>

namespace lrnav::fw {

namespace {
constexpr float kDegPerRad = 57.29577951308232f;
}

uint8_t flight_flags(const Telemetry& t, const hal::BaseStatus& base) {
  uint8_t f = 0;
  const PerceptionSample& p = t.perception;
  if (p.valid) f |= kFlightFrameValid;
  if (p.gated) f |= kFlightGated;
  if (p.heading_valid) f |= kFlightHeadingValid;
  if (p.distance_valid) f |= kFlightDistanceValid;
  if (base.motors_enabled) f |= kFlightMotorsEnabled;
  if (!t.motion_allowed) f |= kFlightProtectiveStop;  // the motion watchdog holds the robot
  if ((t.faults & fault_base_stall) != 0) f |= kFlightCollision;
  return f;
}

void RunRecorder::append(FlightRecord& r) {
  if (!rec_.is_open()) return;
  if (!rec_.append(r).ok()) ++failures_;
}

void RunRecorder::event(RunEvent code, uint16_t arg, int64_t t_us, uint8_t state, const char* text) {
  FlightRecord r;
  r.kind = FlightKind::event;
  r.t_us = t_us;
  r.state = state;
  r.event.code = static_cast<uint16_t>(code);
  r.event.arg = arg;
  // Truncated to the record's 35 characters.
  size_t i = 0;
  for (; text != nullptr && text[i] != '\0' && i + 1 < sizeof r.event.text; ++i) r.event.text[i] = text[i];
  r.event.text[i] = '\0';
  append(r);
}

void RunRecorder::on_tick(const Telemetry& t, const hal::BaseStatus& base, const hal::CameraStatus& camera) {
  const uint8_t state = static_cast<uint8_t>(t.state);
  FlightRecord r;
  r.kind = FlightKind::tick;
  r.t_us = t.t_us;
  r.state = state;
  r.flags = flight_flags(t, base);
  const PerceptionSample& p = t.perception;
  r.tick.heading_deg = p.heading_deg;
  r.tick.heading_raw_deg = p.heading_raw_deg;
  r.tick.distance_m = p.distance_m;
  r.tick.entropy = p.entropy;
  r.tick.cmd_v_mps = t.cmd.v_mps;
  r.tick.cmd_w_dps = t.cmd.w_radps * kDegPerRad;  // counter-clockwise positive, like the odometry
  r.tick.odom_x_m = static_cast<float>(t.odom.x_m);
  r.tick.odom_y_m = static_cast<float>(t.odom.y_m);
  r.tick.odom_theta_deg = static_cast<float>(t.odom.theta_rad) * kDegPerRad;
  r.tick.faults = t.faults;
  append(r);

  char text[64];
  for (int i = 0; i < t.n_transitions; ++i) {
    const explore::Transition& tr = t.transitions[static_cast<size_t>(i)];
    std::snprintf(text, sizeof text, "%s>%s %s", explore::state_name(tr.from), explore::state_name(tr.to),
                  explore::reason_name(tr.reason));
    event(RunEvent::transition, static_cast<uint16_t>(tr.reason), tr.t_us, static_cast<uint8_t>(tr.to), text);
  }
  const uint8_t changed = static_cast<uint8_t>(t.faults ^ faults_);
  for (uint8_t bit = 1; bit != 0; bit = static_cast<uint8_t>(bit << 1)) {
    if ((changed & bit) == 0) continue;
    const bool on = (t.faults & bit) != 0;
    event(on ? RunEvent::fault_raised : RunEvent::fault_cleared, bit, t.t_us, state, fault_name(bit));
  }
  faults_ = t.faults;
  if (first_ || base.state != base_) {
    event(RunEvent::base_state, static_cast<uint16_t>(base.state), t.t_us, state, hal::base_state_name(base.state));
    base_ = base.state;
  }
  if (first_ || camera.state != camera_) {
    event(RunEvent::camera_state, static_cast<uint16_t>(camera.state), t.t_us, state,
          hal::camera_state_name(camera.state));
    camera_ = camera.state;
  }
  first_ = false;
}

void RunRecorder::task_stats(const sched::Scheduler& s, int64_t t_us, uint8_t state) {
  for (int i = 0; i < s.size(); ++i) {
    const sched::TaskStats& st = s.stats(i);
    FlightRecord r;
    r.kind = FlightKind::task_stats;
    r.t_us = t_us;
    r.state = state;
    const char* name = s.task(i).name;
    size_t k = 0;
    for (; name != nullptr && name[k] != '\0' && k + 1 < sizeof r.task.name; ++k) r.task.name[k] = name[k];
    r.task.name[k] = '\0';
    r.task.count = st.count;
    r.task.overruns = st.overruns;
    r.task.skips = st.skips;
    r.task.mean_us = st.mean_us();
    r.task.max_us = static_cast<float>(st.max_us);
    r.task.reserved = st.slips;
    append(r);
  }
  const sched::TickStats& ts = s.tick_stats();
  FlightRecord r;
  r.kind = FlightKind::task_stats;
  r.t_us = t_us;
  r.state = state;
  std::memcpy(r.task.name, "tick", 5);
  r.task.count = ts.ticks;
  r.task.overruns = ts.overruns;
  r.task.mean_us = ts.mean_us();
  r.task.max_us = static_cast<float>(ts.max_us);
  append(r);
}

}  // namespace lrnav::fw
