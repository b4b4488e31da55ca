// SPDX-License-Identifier: MIT
#include "firmware/controller.h"

#include <cmath>

#include "firmware/explorer_input.h"

namespace lrnav::fw {

namespace {
constexpr const char* kComp = "controller";

bool bad_budget(uint32_t b) { return b == 0 || b > 1000000u; }
}  // namespace

const char* fault_name(uint8_t bit) {
  switch (bit) {
    case fault_none: return "none";
    case fault_perception_stale: return "perception_stale";
    case fault_camera_stall: return "camera_stall";
    case fault_base_lost: return "base_lost";
    case fault_base_stall: return "base_stall";
    case fault_perception_invalid: return "perception_invalid";
    case fault_battery_low: return "battery_low";
    default: return "unknown";
  }
}

Status validate(const ControllerConfig& c, const char** why) {
  const char* w = nullptr;
  if (!(c.frame_rate_hz >= 1.0f && c.frame_rate_hz <= 240.0f)) w = "frame_rate_hz must be 1..240";
  else if (!(c.base_rate_hz >= 1.0f && c.base_rate_hz <= 240.0f)) w = "base_rate_hz must be 1..240";
  else if (!(c.stats_period_s >= 0.1f && c.stats_period_s <= 3600.0f)) w = "stats_period_s must be 0.1..3600";
  else if (bad_budget(c.tick_budget_us)) w = "tick_budget_us must be 1..1000000";
  else if (bad_budget(c.camera_budget_us) || c.camera_budget_us > c.tick_budget_us)
    w = "camera_budget_us must be 1..tick_budget_us";
  else if (bad_budget(c.explorer_budget_us) || c.explorer_budget_us > c.tick_budget_us)
    w = "explorer_budget_us must be 1..tick_budget_us";
  else if (bad_budget(c.watchdog_budget_us)) w = "watchdog_budget_us must be 1..1000000";
  else if (bad_budget(c.base_budget_us) || c.base_budget_us > c.tick_budget_us)
    w = "base_budget_us must be 1..tick_budget_us";
  else if (bad_budget(c.stats_budget_us) || c.stats_budget_us > c.tick_budget_us)
    w = "stats_budget_us must be 1..tick_budget_us";
  else if (c.camera_wait_ms < 0 || c.camera_wait_ms > 100) w = "camera_wait_ms must be 0..100";
  else if (c.perception_timeout_us < 10000 || c.perception_timeout_us > 5000000)
    w = "perception_timeout_us must be 10000..5000000";
  else if (c.camera_stall_us < 10000 || c.camera_stall_us > 5000000)
    w = "camera_stall_us must be 10000..5000000";
  else if (c.base_timeout_us < 10000 || c.base_timeout_us > 5000000)
    w = "base_timeout_us must be 10000..5000000";
  else if (!(c.invalid_turn_dps >= 0.0f && c.invalid_turn_dps <= 300.0f)) w = "invalid_turn_dps must be 0..300";
  else if (!(c.invalid_rotate_max_s >= 0.0f && c.invalid_rotate_max_s <= 3600.0f))
    w = "invalid_rotate_max_s must be 0..3600";
  else if (!(c.invalid_reverse_mps >= 0.0f && c.invalid_reverse_mps <= 0.5f))
    w = "invalid_reverse_mps must be 0..0.5";
  else if (!(c.rotate_room_m >= 0.0f && c.rotate_room_m <= 1.0f)) w = "rotate_room_m must be 0..1";
  else if (!(c.cue_learn_margin_m >= 0.0f && c.cue_learn_margin_m <= 2.0f)) w = "cue_learn_margin_m must be 0..2";
  else if (!(c.safety.stop_distance_m >= 0.05f && c.safety.stop_distance_m <= 3.0f))
    w = "safety.stop_distance_m must be 0.05..3";
  else if (!(c.safety.slow_distance_m > c.safety.stop_distance_m && c.safety.slow_distance_m <= 5.0f))
    w = "safety.slow_distance_m must be above stop_distance_m and at most 5";
  else if (!(c.safety.lookahead_m >= c.safety.slow_distance_m && c.safety.lookahead_m <= 6.0f))
    w = "safety.lookahead_m must be slow_distance_m..6";
  else if (!(c.safety.max_speed_mps > 0.0f && c.safety.max_speed_mps <= 1.5f)) w = "safety.max_speed_mps must be in (0, 1.5]";
  else if (c.safety.sonar_stale_us < 10000 || c.safety.sonar_stale_us > 5000000)
    w = "safety.sonar_stale_us must be 10000..5000000";
  else if (c.safety.ring_stale_us < 10000 || c.safety.ring_stale_us > 5000000)
    w = "safety.ring_stale_us must be 10000..5000000";
  else if (c.safety.sonar_memory_us < 0 || c.safety.sonar_memory_us > 5000000)
    w = "safety.sonar_memory_us must be 0..5000000";
  else if (c.safety.clear_hold_us < 0 || c.safety.clear_hold_us > 60000000)
    w = "safety.clear_hold_us must be 0..60000000";
  else if (c.safety.blocked_after_us < 100000 || c.safety.blocked_after_us > 600000000)
    w = "safety.blocked_after_us must be 100000..600000000";
  else if (!(c.battery_low_v >= 0.0f && c.battery_low_v <= 60.0f)) w = "battery_low_v must be 0..60";
  else if (!(c.battery_ok_v >= c.battery_low_v && c.battery_ok_v <= 60.0f))
    w = "battery_ok_v must be battery_low_v..60";
  if (w != nullptr) {
    if (why != nullptr) *why = w;
    return Errc::invalid_argument;
  }
  const char* ew = nullptr;
  if (!explore::validate(c.explorer, &ew)) {
    if (why != nullptr) *why = ew;
    return Errc::invalid_argument;
  }
  if (why != nullptr) *why = "";
  return {};
}

Controller::Controller(hal::Camera& camera, hal::Base& base, hal::Clock& clock, hal::Log& log,
                       PerceptionStage& perception, const hal::Clock* cpu)
    : camera_(camera), base_(base), clock_(clock), log_(log), perception_(perception),
      cpu_(cpu != nullptr ? *cpu : clock) {}

Status Controller::init(const ControllerConfig& cfg) {
  const char* why = nullptr;
  if (Status s = validate(cfg, &why); !s) {
    hal::logf(log_, hal::LogLevel::error, kComp, "invalid configuration: %s", why);
    return s;
  }
  cfg_ = cfg;
  // The task table: constant after init. Priority 0 runs first in a tick.
  const sched::TaskSpec table[] = {
      {"camera", &Controller::task_camera, this, cfg.frame_rate_hz, cfg.camera_budget_us, 0, false},
      {"explorer", &Controller::task_explorer, this, cfg.frame_rate_hz, cfg.explorer_budget_us, 1, false},
      {"watchdog", &Controller::task_watchdog, this, 0.0f, cfg.watchdog_budget_us, 2, true},
      {"base", &Controller::task_base, this, cfg.base_rate_hz, cfg.base_budget_us, 3, false},
      {"stats", &Controller::task_stats, this, 1.0f / cfg.stats_period_s, cfg.stats_budget_us, 9, false},
  };
  if (Status s = sched_.init(table, static_cast<int>(sizeof table / sizeof table[0]), cfg.tick_budget_us); !s) {
    hal::logf(log_, hal::LogLevel::error, kComp, "task table rejected at task %d: %s",
              sched_.bad_task(), sched_.bad_reason());
    return s;
  }
  explore::ExplorerConfig ec = cfg.explorer;
  ec.path_free = &Controller::path_free_hook;  // the wall guard asks the layer (sonars only)
  ec.path_free_ctx = this;
  if (Status s = explorer_.init(ec); !s) {
    hal::logf(log_, hal::LogLevel::error, kComp, "explorer rejected its configuration");
    return s;
  }
  safety_.init(cfg.safety);
  cue_.init(cfg.cue);
  tel_ = Telemetry{};
  initialised_ = true;
  return {};
}

Status Controller::start() {
  if (!initialised_) return Errc::bad_state;
  if (Status s = camera_.start(); !s) {
    hal::logf(log_, hal::LogLevel::error, kComp, "camera start failed: %s", errc_name(s.code));
    return s;
  }
  if (Status s = base_.open(); !s) {
    hal::logf(log_, hal::LogLevel::error, kComp, "base open failed: %s", errc_name(s.code));
    camera_.stop();
    return s;
  }
  (void)base_.command_velocity(0.0f, 0.0f);
  if (Status s = base_.enable_motors(true); !s) {
    hal::logf(log_, hal::LogLevel::error, kComp, "enabling the motors failed: %s", errc_name(s.code));
    base_.close();
    camera_.stop();
    return s;
  }
  started_us_ = clock_.now_us();
  explorer_.reset(started_us_);
  // The protective layer: the ring the base reports, or the vision cue alone.
  n_sonars_ = base_.sonar_count();
  if (n_sonars_ < 0) n_sonars_ = 0;
  if (n_sonars_ > kSafetyMaxSonars) n_sonars_ = kSafetyMaxSonars;
  for (int i = 0; i < n_sonars_; ++i) {
    const hal::SonarPose p = base_.sonar_pose(i);
    sonar_[static_cast<size_t>(i)] = SafetySonar{p.x_m, p.y_m, p.heading_deg, 0.0f, 0, false};
  }
  lrnav::SafetyConfig sc = cfg_.safety;
  sc.require_sonar = n_sonars_ > 0;
  safety_.init(sc);
  cue_.reset();
  last_cue_us_ = -1;
  tel_.n_sonars = n_sonars_;
  if (n_sonars_ == 0) {
    hal::logf(log_, hal::LogLevel::warning, "safety",
              cfg_.vision_cue ? "the base reports no sonars: the protective layer relies on the vision obstacle cue alone"
                              : "the base reports no sonars and the vision cue is off: the protective layer cannot see obstacles");
  } else {
    hal::logf(log_, hal::LogLevel::notice, "safety", "protective layer: %d sonars%s, stop below %.2f m, slow below %.2f m",
              n_sonars_, cfg_.vision_cue ? " and the vision cue" : "", static_cast<double>(sc.stop_distance_m),
              static_cast<double>(sc.slow_distance_m));
  }
  last_frame_us_ = -1;
  last_valid_us_ = -1;
  last_output_us_ = -1;
  prev_faults_ = 0;
  started_ = true;
  hal::logf(log_, hal::LogLevel::notice, kComp, "started: %d tasks, tick budget %u us, perception '%s'",
            sched_.size(), static_cast<unsigned>(cfg_.tick_budget_us), perception_.name());
  return {};
}

void Controller::stop() {
  if (!started_) return;
  (void)base_.command_velocity(0.0f, 0.0f);
  (void)base_.update(clock_.now_us());
  (void)base_.enable_motors(false);
  base_.close();
  camera_.stop();
  started_ = false;
  log_stats(hal::LogLevel::info);
}

void Controller::tick() { tick_at(clock_.now_us()); }

void Controller::tick_at(int64_t now_us) {
  if (!started_) return;
  tel_.t_us = now_us;
  ++tel_.tick;
  tel_.new_frame = false;
  tel_.n_transitions = 0;
  sched_.tick(now_us, cpu_);
}

int64_t Controller::next_tick_us() const { return sched_.next_due_us(); }

void Controller::task_camera(void* self, int64_t now) { static_cast<Controller*>(self)->run_camera(now); }
void Controller::task_explorer(void* self, int64_t now) { static_cast<Controller*>(self)->run_explorer(now); }
void Controller::task_watchdog(void* self, int64_t now) { static_cast<Controller*>(self)->run_watchdog(now); }
void Controller::task_base(void* self, int64_t now) { static_cast<Controller*>(self)->run_base(now); }
void Controller::task_stats(void* self, int64_t now) { static_cast<Controller*>(self)->run_stats(now); }

void Controller::run_camera(int64_t now_us) {
  const Status s = camera_.next_frame(frame_, cfg_.camera_wait_ms);
  if (!s) {
    if (s.code == Errc::timeout) ++tel_.camera_timeouts;
    return;
  }
  last_frame_us_ = now_us;
  const float speed = tel_.odom.v_mps;
  const PerceptionSample p = perception_.process(frame_.frame, frame_.t_us, speed);
  tel_.perception = p;
  tel_.perception_t_us = frame_.t_us;
  tel_.new_frame = true;
  ++tel_.frames;
  last_output_us_ = now_us;
  if (p.valid) last_valid_us_ = now_us;
  if (cfg_.vision_cue) {
    // The floor model learns while the sonars see the straight path free beyond the floor the
    // cue's region sees (then the region is floor, whatever the cue thinks: a model learned
    // from a wall or a box recovers); not at all while they see something nearer or are stale.
    // Without sonars the cue learns from the frames it finds clear itself.
    FloorTeacher teacher = FloorTeacher::self;
    if (n_sonars_ > 0) {
      const SafetyInput si = sonar_input(now_us);
      const float need = cue_.region_far_m() + cfg_.cue_learn_margin_m;
      teacher = safety_.sonar_free_ahead(si, need) >= need ? FloorTeacher::outside_clear : FloorTeacher::outside_busy;
    }
    tel_.cue = cue_.update(frame_.frame, teacher);
    last_cue_us_ = now_us;
  }
}

void Controller::run_explorer(int64_t now_us) {
  explore::Input in;
  in.t_us = now_us;
  const PerceptionSample& p = tel_.perception;
  // Perception older than the timeout is not used for steering.
  const bool fresh = last_valid_us_ >= 0 && now_us - last_valid_us_ <= cfg_.perception_timeout_us;
  in.percept = explorer_percept(p, fresh);
  const hal::Odometry& o = tel_.odom;
  in.odom.theta_rad = o.theta_rad;
  in.odom.v_mps = o.v_mps;
  in.odom.w_radps = o.w_radps;
  in.odom.x_m = o.x_m;
  in.odom.y_m = o.y_m;
  in.base_stalled = (tel_.faults & fault_base_stall) != 0;
  // A protective stop is no stall: the explorer waits for path_blocked (the layer's bounded
  // wait for something that moves to pass) instead of backing off after stall_time_s.
  const bool layer_stops = tel_.safety.action == SafetyAction::stop || tel_.safety.action == SafetyAction::hold;
  in.motion_inhibited = !tel_.motion_allowed || layer_stops;
  in.path_stopped = layer_stops && tel_.safety.reason != SafetyReason::starting;
  in.path_blocked = tel_.path_blocked;
  if (n_sonars_ > 0) {
    in.room_to_rotate = safety_.room_to_rotate(sonar_input(now_us), cfg_.rotate_room_m);
  }
  explorer_now_us_ = now_us;
  tel_.explorer_cmd = explorer_.step(in);
  explore::Transition tr;
  while (explorer_.pop_transition(tr)) {
    hal::logf(log_, hal::LogLevel::info, "explorer", "t=%.3f %s -> %s (%s)",
              static_cast<double>(tr.t_us - started_us_) * 1e-6, explore::state_name(tr.from),
              explore::state_name(tr.to), explore::reason_name(tr.reason));
    // Into a new corridor after a turn: the heading filter starts afresh.
    // Back on the same axis after a side probe (go_straight) the distance to the end is kept.
    if (tr.to == explore::State::follow && tr.from != explore::State::startup) {
      if (tr.reason == explore::Reason::go_straight) perception_.reset_heading();
      else perception_.reset();
    }
    if (tel_.n_transitions < kTelemetryTransitions)
      tel_.transitions[static_cast<size_t>(tel_.n_transitions++)] = tr;
  }
  tel_.state = explorer_.state();
  tel_.reason = explorer_.last_reason();
}

void Controller::run_watchdog(int64_t now_us) {
  uint8_t f = fault_none;
  const int64_t valid_ref = last_valid_us_ >= 0 ? last_valid_us_ : started_us_;
  const int64_t output_ref = last_output_us_ >= 0 ? last_output_us_ : started_us_;
  const int64_t frame_ref = last_frame_us_ >= 0 ? last_frame_us_ : started_us_;
  if (last_output_us_ < 0 || now_us - output_ref > cfg_.perception_timeout_us) f |= fault_perception_stale;
  const bool invalid = last_valid_us_ < 0 || now_us - valid_ref > cfg_.perception_timeout_us;
  if (invalid) f |= fault_perception_invalid;
  const hal::CameraState cs = camera_.status().state;
  if (now_us - frame_ref > cfg_.camera_stall_us || cs != hal::CameraState::streaming)
    f |= fault_camera_stall;
  const hal::BaseStatus bs = base_.status();
  if (bs.state != hal::BaseState::enabled || !bs.motors_enabled) f |= fault_base_lost;
  if (cfg_.require_base_rx && (bs.last_rx_us <= 0 || now_us - bs.last_rx_us > cfg_.base_timeout_us))
    f |= fault_base_lost;
  if (bs.stall_left || bs.stall_right || bs.bumpers != 0) f |= fault_base_stall;
  if (bs.battery_v > 0.0f) {
    const bool was_low = (prev_faults_ & fault_battery_low) != 0;
    if (bs.battery_v < cfg_.battery_low_v || (was_low && bs.battery_v < cfg_.battery_ok_v)) f |= fault_battery_low;
  }

  const uint8_t gating =
      f & static_cast<uint8_t>(fault_perception_stale | fault_camera_stall | fault_base_lost | fault_battery_low);
  const float invalid_s = static_cast<float>(static_cast<double>(now_us - valid_ref) * 1e-6);
  const bool allowed = gating == 0 && !(invalid && invalid_s > cfg_.invalid_rotate_max_s);
  const bool translate = allowed && !invalid;
  if (!allowed && tel_.motion_allowed) tel_.fault_since_us = now_us;
  if (allowed) tel_.fault_since_us = -1;
  tel_.motion_allowed = allowed;
  tel_.faults = f;
  const uint8_t changed = static_cast<uint8_t>(f ^ prev_faults_);
  for (uint8_t bit = 1; bit != 0 && bit <= fault_battery_low; bit = static_cast<uint8_t>(bit << 1)) {
    if ((changed & bit) == 0) continue;
    const bool on = (f & bit) != 0;
    const char* act = bit == fault_perception_invalid ? "raised: no translation"
                      : bit == fault_base_stall        ? "raised"
                                                       : "raised: commanding zero velocity";
    const hal::LogLevel lvl = !on ? hal::LogLevel::notice
                              : bit == fault_perception_invalid ? hal::LogLevel::info
                                                                : hal::LogLevel::warning;
    hal::logf(log_, lvl, "watchdog", "%s %s",
              fault_name(bit), on ? act : "cleared");
  }
  prev_faults_ = f;
  tel_.translation_allowed = translate;
  explore::Command c = allowed ? tel_.explorer_cmd : explore::Command{};
  // A stall or bumper bit: no forward command from this tick on (the explorer's own reaction,
  // backing off, is rate-limited and would keep pushing for a few hundred ms); reversing and
  // turning stay allowed so it can back away.
  if ((f & fault_base_stall) != 0 && c.v_mps > 0.0f) c.v_mps = 0.0f;
  if (!translate) {
    // Only reversing (the back-off from a wall) at a limited speed; never forward.
    c.v_mps = allowed && c.v_mps < 0.0f ? std::fmax(c.v_mps, -cfg_.invalid_reverse_mps) : 0.0f;
    const float wmax = cfg_.invalid_turn_dps * 0.017453292519943295f;
    c.w_radps = c.w_radps > wmax ? wmax : (c.w_radps < -wmax ? -wmax : c.w_radps);
  }
  // The protective layer has the last word: the base gets its output and nothing else.
  SafetyInput si = sonar_input(now_us);
  si.v_mps = c.v_mps;
  si.w_radps = c.w_radps;
  si.vision_valid = cfg_.vision_cue && tel_.cue.valid && last_cue_us_ >= 0 &&
                    now_us - last_cue_us_ <= cfg_.perception_timeout_us;
  si.vision_free_m = tel_.cue.detected ? tel_.cue.free_m : safety_.config().lookahead_m + 1.0f;
  add_odometry(si);
  const SafetyOutput so = safety_.filter(si);
  tel_.safety = so;
  c.v_mps = so.v_mps;
  c.w_radps = so.w_radps;
  tel_.path_blocked = safety_.path_blocked(now_us);
  tel_.protective_stops = safety_.protective_stops();
  tel_.interventions = safety_.interventions();
  SafetyEvent ev[SafetyLayer::kEventCapacity];
  const int nev = safety_.drain_events(ev, SafetyLayer::kEventCapacity);
  tel_.safety_events = nev;
  for (int i = 0; i < nev; ++i) {
    const SafetyEvent& e = ev[i];
    const hal::LogLevel lvl = e.action == SafetyAction::stop ? hal::LogLevel::notice : hal::LogLevel::info;
    hal::logf(log_, lvl, "safety", "t=%.3f %s (%s), free %.2f m, stops %u, interventions %u",
              static_cast<double>(e.t_us - started_us_) * 1e-6, safety_action_name(e.action),
              safety_reason_name(e.reason), static_cast<double>(e.free_m), tel_.protective_stops, tel_.interventions);
  }
  tel_.cmd = c;
  (void)base_.command_velocity(tel_.cmd.v_mps, tel_.cmd.w_radps);
}

void Controller::run_base(int64_t now_us) {
  (void)base_.update(now_us);
  tel_.odom = base_.odometry();
  for (int i = 0; i < n_sonars_; ++i) {
    const hal::SonarReading r = base_.sonar(i);
    SafetySonar& s = sonar_[static_cast<size_t>(i)];
    s.range_m = r.range_m;
    s.t_us = r.t_us;
    s.valid = r.valid;
  }
}

float Controller::path_free_hook(void* self, float v_mps, float w_radps) {
  Controller& c = *static_cast<Controller*>(self);
  if (c.n_sonars_ <= 0) return -1.0f;
  SafetyInput si = c.sonar_input(c.explorer_now_us_);
  si.v_mps = v_mps;
  si.w_radps = w_radps;
  c.add_odometry(si);
  c.safety_.observe(si);  // the readings the layer's next filter() judges the command with
  return c.safety_.sonar_free_along(si);
}

void Controller::add_odometry(SafetyInput& si) const {
  // Odometry places each sonar reading where it was taken (the echo model's memory).
  si.odom_valid = tel_.odom.t_us > 0 && std::isfinite(tel_.odom.x_m) && std::isfinite(tel_.odom.y_m) &&
                  std::isfinite(tel_.odom.theta_rad);
  si.odom_x_m = tel_.odom.x_m;
  si.odom_y_m = tel_.odom.y_m;
  si.odom_theta_rad = tel_.odom.theta_rad;
  si.odom_t_us = tel_.odom.t_us;
}

SafetyInput Controller::sonar_input(int64_t now_us) const {
  SafetyInput si;
  si.t_us = now_us;
  si.n_sonars = n_sonars_;
  si.sonar = sonar_;
  return si;
}

void Controller::run_stats(int64_t) { log_stats(hal::LogLevel::debug); }

void Controller::log_stats(hal::LogLevel level) {
  if (static_cast<int>(level) > static_cast<int>(log_.threshold)) return;
  const sched::TickStats& ts = sched_.tick_stats();
  hal::logf(log_, level, "sched", "ticks=%u mean=%.1fus max=%uus overruns=%u", ts.ticks,
            static_cast<double>(ts.mean_us()), ts.max_us, ts.overruns);
  for (int i = 0; i < sched_.size(); ++i) {
    const sched::TaskStats& s = sched_.stats(i);
    hal::logf(log_, level, "sched", "%-9s n=%u min=%u mean=%.1f max=%u us overruns=%u slips=%u skips=%u",
              sched_.task(i).name, s.count, s.min_us, static_cast<double>(s.mean_us()), s.max_us,
              s.overruns, s.slips, s.skips);
  }
}

}  // namespace lrnav::fw
