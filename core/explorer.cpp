// SPDX-License-Identifier: MIT
#include "core/explorer.h"

#include <cmath>
#include <numbers>

namespace lrnav::explore {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr float kDeg = static_cast<float>(kPi / 180.0);

float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
bool in(float v, float lo, float hi) { return std::isfinite(v) && v >= lo && v <= hi; }
}  // namespace

double wrap_pi(double a) {
  if (!std::isfinite(a)) return 0.0;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

const char* state_name(State s) {
  switch (s) {
    case State::startup: return "startup";
    case State::follow: return "follow";
    case State::approach: return "approach";
    case State::stop_at_end: return "stop_at_end";
    case State::side_stop: return "side_stop";
    case State::side_advance: return "side_advance";
    case State::probe_first: return "probe_first";
    case State::probe_second: return "probe_second";
    case State::scan: return "scan";
    case State::turn: return "turn";
    case State::turn_around: return "turn_around";
    case State::recover: return "recover";
    case State::back_off: return "back_off";
  }
  return "unknown";
}

const char* reason_name(Reason r) {
  switch (r) {
    case Reason::none: return "none";
    case Reason::perception_ready: return "perception_ready";
    case Reason::startup_timeout: return "startup_timeout";
    case Reason::started_at_end: return "started_at_end";
    case Reason::end_detected: return "end_detected";
    case Reason::at_turn_point: return "at_turn_point";
    case Reason::stopped: return "stopped";
    case Reason::first_side_open: return "first_side_open";
    case Reason::first_side_closed: return "first_side_closed";
    case Reason::second_side_open: return "second_side_open";
    case Reason::dead_end: return "dead_end";
    case Reason::scan_classified: return "scan_classified";
    case Reason::scan_best_entropy: return "scan_best_entropy";
    case Reason::turn_done: return "turn_done";
    case Reason::turn_timeout: return "turn_timeout";
    case Reason::facing_wall: return "facing_wall";
    case Reason::too_close_to_wall: return "too_close_to_wall";
    case Reason::perception_invalid: return "perception_invalid";
    case Reason::stalled: return "stalled";
    case Reason::recovered_stop: return "recovered_stop";
    case Reason::backed_off: return "backed_off";
    case Reason::probe_point: return "probe_point";
    case Reason::go_straight: return "go_straight";
    case Reason::at_opening_centre: return "at_opening_centre";
    case Reason::path_blocked: return "path_blocked";
    case Reason::way_ahead_open: return "way_ahead_open";
    case Reason::turn_blocked: return "turn_blocked";
    case Reason::opening_cue: return "opening_cue";
    case Reason::wall_ahead: return "wall_ahead";
  }
  return "unknown";
}

Status validate(const ExplorerConfig& c, const char** why) {
  const char* w = nullptr;
  if (!in(c.max_speed_mps, 0.01f, 2.0f)) w = "max_speed_mps must be 0.01..2";
  else if (!in(c.max_turn_dps, 1.0f, 300.0f)) w = "max_turn_dps must be 1..300";
  else if (!in(c.accel_mps2, 0.01f, 10.0f)) w = "accel_mps2 must be 0.01..10";
  else if (!in(c.turn_accel_dps2, 1.0f, 2000.0f)) w = "turn_accel_dps2 must be 1..2000";
  else if (!in(c.heading_gain, 0.0f, 20.0f)) w = "heading_gain must be 0..20";
  else if (!in(c.lateral_gain, 0.0f, 10.0f)) w = "lateral_gain must be 0..10";
  else if (!in(c.max_lateral_heading_deg, 0.0f, 45.0f)) w = "max_lateral_heading_deg must be 0..45";
  else if (!in(c.stop_distance_m, 0.3f, 10.0f)) w = "stop_distance_m must be 0.3..10";
  else if (!in(c.turn_distance_m, 0.3f, 10.0f)) w = "turn_distance_m must be 0.3..10";
  else if (!in(c.approach_speed_mps, 0.01f, c.max_speed_mps)) w = "approach_speed_mps must be 0.01..max_speed_mps";
  else if (!in(c.slow_zone_m, 0.0f, 20.0f)) w = "slow_zone_m must be 0..20";
  else if (!in(c.min_speed_frac, 0.0f, 1.0f)) w = "min_speed_frac must be 0..1";
  else if (!in(c.align_heading_deg, 1.0f, 90.0f)) w = "align_heading_deg must be 1..90";
  else if (c.end_confirm_frames < 1 || c.end_confirm_frames > 100) w = "end_confirm_frames must be 1..100";
  else if (!in(c.end_check_m, 0.0f, 5.0f)) w = "end_check_m must be 0..5";
  else if (!in(c.end_wall_tol_m, 0.01f, 5.0f)) w = "end_wall_tol_m must be 0.01..5";
  else if (!in(c.open_ahead_drop_bits, 0.0f, 8.0f)) w = "open_ahead_drop_bits must be 0..8";
  else if (c.open_ahead_frames < 1 || c.open_ahead_frames > 32) w = "open_ahead_frames must be 1..32";
  else if (!in(c.false_end_skip_m, 0.0f, 10.0f)) w = "false_end_skip_m must be 0..10";
  else if (!in(c.open_ahead_ref_m, 0.0f, 100.0f)) w = "open_ahead_ref_m must be 0..100";
  else if (!in(c.follow_settle_s, 0.0f, 10.0f)) w = "follow_settle_s must be 0..10";
  else if (!in(c.too_close_m, 0.0f, c.stop_distance_m)) w = "too_close_m must be 0..stop_distance_m";
  else if (!in(c.side_clearance_m, 0.0f, 2.0f)) w = "side_clearance_m must be 0..2";
  else if (!in(c.robot_half_width_m, 0.05f, 1.0f)) w = "robot_half_width_m must be 0.05..1";
  else if (!in(c.lateral_min_width_m, 0.1f, 20.0f)) w = "lateral_min_width_m must be 0.1..20";
  else if (!in(c.lateral_max_width_m, c.lateral_min_width_m, 20.0f)) w = "lateral_max_width_m must be lateral_min_width_m..20";
  else if (!in(c.lateral_max_heading_deg, 0.0f, 45.0f)) w = "lateral_max_heading_deg must be 0..45";
  else if (!in(c.lateral_gate_m, 0.01f, 5.0f)) w = "lateral_gate_m must be 0.01..5";
  else if (!in(c.lateral_meas_gain, 0.0f, 1.0f)) w = "lateral_meas_gain must be 0..1";
  else if (c.lateral_confirm < 1 || c.lateral_confirm > 1000) w = "lateral_confirm must be 1..1000";
  else if (c.lateral_resync_frames < 1 || c.lateral_resync_frames > 1000) w = "lateral_resync_frames must be 1..1000";
  else if (!in(c.lateral_hold_m, 0.0f, 100.0f)) w = "lateral_hold_m must be 0..100";
  else if (c.close_confirm_frames < 1 || c.close_confirm_frames > 1000) w = "close_confirm_frames must be 1..1000";
  else if (!in(c.invalid_stop_s, 0.0f, 10.0f)) w = "invalid_stop_s must be 0..10";
  else if (!in(c.invalid_recover_s, c.invalid_stop_s, 60.0f)) w = "invalid_recover_s must be invalid_stop_s..60";
  else if (!in(c.stopped_speed_mps, 0.001f, 0.5f)) w = "stopped_speed_mps must be 0.001..0.5";
  else if (!in(c.stop_timeout_s, 0.1f, 30.0f)) w = "stop_timeout_s must be 0.1..30";
  else if (!in(c.probe_sample_s, 0.0f, 10.0f)) w = "probe_sample_s must be 0..10";
  else if (!in(c.open_fraction, 0.0f, 1.0f)) w = "open_fraction must be 0..1";
  else if (!in(c.open_min_gain_bits, 0.0f, 8.0f)) w = "open_min_gain_bits must be 0..8";
  else if (!in(c.side_probe_interval_m, 0.0f, 100.0f)) w = "side_probe_interval_m must be 0..100";
  else if (!in(c.side_probe_min_end_m, 0.0f, 100.0f)) w = "side_probe_min_end_m must be 0..100";
  else if (!in(c.side_open_drop_bits, 0.0f, 8.0f)) w = "side_open_drop_bits must be 0..8";
  else if (!in(c.side_probe_first_m, 0.0f, 20.0f)) w = "side_probe_first_m must be 0..20";
  else if (!in(c.side_edge_step_m, 0.0f, 2.0f)) w = "side_edge_step_m must be 0..2";
  else if (c.side_edge_max_steps < 1 || c.side_edge_max_steps > 50) w = "side_edge_max_steps must be 1..50";
  else if (!in(c.side_edge_timeout_s, 1.0f, 600.0f)) w = "side_edge_timeout_s must be 1..600";
  else if (!in(c.side_advance_m, 0.0f, 5.0f)) w = "side_advance_m must be 0..5";
  else if (!in(c.side_memory_radius_m, 0.0f, 5.0f)) w = "side_memory_radius_m must be 0..5";
  else if (c.side_cue_frames < 0 || c.side_cue_frames > 1000) w = "side_cue_frames must be 0..1000";
  else if (!in(c.side_cue_ahead_m, 0.0f, 10.0f)) w = "side_cue_ahead_m must be 0..10";
  else if (!in(c.probe_align_max_deg, 0.0f, 45.0f)) w = "probe_align_max_deg must be 0..45";
  else if (!in(c.branch_match_radius_m, 0.2f, 10.0f)) w = "branch_match_radius_m must be 0.2..10";
  else if (!in(c.heading_snap_gain, 0.0f, 1.0f)) w = "heading_snap_gain must be 0..1";
  else if (!in(c.heading_agree_deg, 0.5f, 45.0f)) w = "heading_agree_deg must be 0.5..45";
  else if (!in(c.heading_trust_s, 0.0f, 30.0f)) w = "heading_trust_s must be 0..30";
  else if (c.heading_resync_frames < 1 || c.heading_resync_frames > 10000) w = "heading_resync_frames must be 1..10000";
  else if (!in(c.pull_reject_deg, 0.0f, 45.0f)) w = "pull_reject_deg must be 0..45";
  else if (!in(c.pull_anchor_gain, 0.0f, 1.0f)) w = "pull_anchor_gain must be 0..1";
  else if (c.pull_confirm_frames < 1 || c.pull_confirm_frames > 1000) w = "pull_confirm_frames must be 1..1000";
  else if (!in(c.pull_hold_m, 0.1f, 100.0f)) w = "pull_hold_m must be 0.1..100";
  else if (!in(c.pull_hold_s, 0.1f, 600.0f)) w = "pull_hold_s must be 0.1..600";
  else if (!in(c.pull_max_deg, 1.0f, 90.0f)) w = "pull_max_deg must be 1..90";
  else if (!in(c.pull_anchor_max_deg, 0.5f, c.pull_max_deg)) w = "pull_anchor_max_deg must be 0.5..pull_max_deg";
  else if (!in(c.align_back_off_m, 0.0f, 2.0f)) w = "align_back_off_m must be 0..2";
  else if (!in(c.turn_tolerance_deg, 0.1f, 30.0f)) w = "turn_tolerance_deg must be 0.1..30";
  else if (!in(c.turn_gain, 0.1f, 20.0f)) w = "turn_gain must be 0.1..20";
  else if (!in(c.min_turn_dps, 0.0f, c.max_turn_dps)) w = "min_turn_dps must be 0..max_turn_dps";
  else if (!in(c.turn_timeout_s, 0.5f, 120.0f)) w = "turn_timeout_s must be 0.5..120";
  else if (!in(c.scan_turn_dps, 1.0f, c.max_turn_dps)) w = "scan_turn_dps must be 1..max_turn_dps";
  else if (!in(c.scan_step_deg, 1.0f, 30.0f)) w = "scan_step_deg must be 1..30";
  else if (!in(c.scan_timeout_s, 1.0f, 600.0f)) w = "scan_timeout_s must be 1..600";
  else if (!in(c.stall_speed_mps, 0.0f, 0.5f)) w = "stall_speed_mps must be 0..0.5";
  else if (!in(c.stall_time_s, 0.1f, 30.0f)) w = "stall_time_s must be 0.1..30";
  else if (!in(c.back_off_m, 0.0f, 2.0f)) w = "back_off_m must be 0..2";
  else if (!in(c.back_off_speed_mps, 0.01f, c.max_speed_mps)) w = "back_off_speed_mps must be 0.01..max_speed_mps";
  else if (!in(c.back_off_timeout_s, 0.1f, 60.0f)) w = "back_off_timeout_s must be 0.1..60";
  else if (!in(c.room_back_off_m, 0.0f, 2.0f)) w = "room_back_off_m must be 0..2";
  else if (!in(c.blocked_back_off_m, 0.0f, 2.0f)) w = "blocked_back_off_m must be 0..2";
  else if (!in(c.blocked_memory_s, 0.0f, 3600.0f)) w = "blocked_memory_s must be 0..3600";
  else if (!in(c.blocked_radius_m, 0.1f, 10.0f)) w = "blocked_radius_m must be 0.1..10";
  else if (!in(c.blocked_retry_s, 0.1f, 600.0f)) w = "blocked_retry_s must be 0.1..600";
  else if (!in(c.blocked_seen_wall_m, 0.0f, 5.0f)) w = "blocked_seen_wall_m must be 0..5";
  else if (!in(c.sonar_guard_m, 0.0f, 2.0f)) w = "sonar_guard_m must be 0..2";
  else if (!in(c.sonar_guard_axis_deg, 0.0f, 45.0f)) w = "sonar_guard_axis_deg must be 0..45";
  else if (!in(c.scan_ahead_drop_bits, 0.0f, 8.0f)) w = "scan_ahead_drop_bits must be 0..8";
  else if (!in(c.keep_right_wall_m, 0.0f, 3.0f)) w = "keep_right_wall_m must be 0..3";
  else if (!in(c.keep_right_max_m, 0.0f, 1.5f)) w = "keep_right_max_m must be 0..1.5";
  else if (!in(c.keep_right_min_width_m, 0.0f, 10.0f)) w = "keep_right_min_width_m must be 0..10";
  else if (!in(c.startup_timeout_s, 0.1f, 600.0f)) w = "startup_timeout_s must be 0.1..600";
  else if (c.startup_valid_frames < 1 || c.startup_valid_frames > 1000) w = "startup_valid_frames must be 1..1000";
  if (why != nullptr) *why = w != nullptr ? w : "";
  return w != nullptr ? Status(Errc::invalid_argument) : Status();
}

Status Explorer::init(const ExplorerConfig& cfg) {
  if (Status s = validate(cfg, nullptr); !s) return s;
  cfg_ = cfg;
  next_left_first_ = cfg.probe_left_first;
  reset(0);
  return {};
}

void Explorer::reset(int64_t t_us) {
  state_ = State::startup;
  last_reason_ = Reason::none;
  state_t0_us_ = t_us;
  last_t_us_ = -1;
  cmd_ = {};
  stats_ = {};
  stats_.state_entries[static_cast<int>(State::startup)] = 1;
  end_frames_ = 0;
  valid_frames_ = 0;
  last_valid_us_ = t_us;
  stall_since_us_ = -1;
  has_corridor_h_ = false;
  has_ahead_ref_ = false;
  h_ahead_ref_ = 0.0f;
  h_open_max_ = 0.0f;
  h_corridor_ = h_wall_ = 0.0f;
  from_stall_ = false;
  from_blocked_turn_ = false;
  blocked_stop_ = false;
  blocked_at_ = {};
  blocked_next_ = 0;
  blocked_react_us_ = -1;
  blocked_back_ = 0;
  reset_lateral();
  next_left_first_ = cfg_.probe_left_first;
  branches_.init(BranchMemoryConfig{cfg_.branch_memory, cfg_.branch_match_radius_m});
  branch_place_ = -1;
  ring_head_ = ring_count_ = 0;
  scan_n_ = 0;
  est_x_ = est_y_ = theta_off_ = 0.0;
  have_axis_ = false;
  agree_frames_ = disagree_frames_ = 0;
  pull_anchored_ = pulled_ = false;
  pull_n_ = 0;
  pull_m_ = 0.0;
  align_back_ = align_back_done_ = false;
  have_theta_ = false;
  travelled_ = 0.0;
  path_m_ = 0.0;
  cue_at_m_ = -1.0;
  probe_gap_m_ = 0.0;
  cue_probe_ = false;
  mid_probe_ = false;
  prev_open_ = this_open_ = 0;
  n_places_ = 0;
  place_ = -1;
  rng_ = cfg_.seed;
}

void Explorer::push_ahead(float h) {
  if (!std::isfinite(h)) return;
  ahead_h_[static_cast<size_t>(ahead_head_)] = h;
  ahead_head_ = (ahead_head_ + 1) % kAheadRing;
  if (ahead_n_ < kAheadRing) ++ahead_n_;
}

bool Explorer::not_wall_ahead() const {
  // The wall reference: the last end wall, else the lowest entropy of the last scan.
  float h_wall = h_wall_;
  if (h_wall <= 0.0f && scan_n_ > 0) {
    h_wall = scan_mean_[0];
    for (int i = 1; i < scan_n_; ++i) h_wall = std::fmin(h_wall, scan_mean_[static_cast<size_t>(i)]);
  }
  if (cfg_.open_ahead_drop_bits <= 0.0f || h_wall <= 0.0f || h_open_max_ - h_wall < cfg_.open_min_gain_bits ||
      ahead_n_ < 3)
    return false;
  const int n = ahead_n_ < cfg_.open_ahead_frames ? ahead_n_ : cfg_.open_ahead_frames;
  float sum = 0.0f;
  for (int k = 1; k <= n; ++k) sum += ahead_h_[static_cast<size_t>((ahead_head_ - k + kAheadRing) % kAheadRing)];
  return sum / static_cast<float>(n) >= h_wall + cfg_.open_fraction * (h_open_max_ - h_wall);
}

bool Explorer::ahead_open() const {
  // The mean of the last open_ahead_frames samples; at the start of a corridor of the ones so
  // far, at least three (the end and facing-wall confirmations take three frames).
  const int n = ahead_n_ < cfg_.open_ahead_frames ? ahead_n_ : cfg_.open_ahead_frames;
  if (cfg_.open_ahead_drop_bits <= 0.0f || !has_ahead_ref_ || n < (cfg_.open_ahead_frames < 3 ? cfg_.open_ahead_frames : 3))
    return false;
  float sum = 0.0f;
  for (int k = 1; k <= n; ++k) sum += ahead_h_[static_cast<size_t>((ahead_head_ - k + kAheadRing) % kAheadRing)];
  return sum / static_cast<float>(n) >= h_ahead_ref_ - cfg_.open_ahead_drop_bits;
}

float Explorer::scan_entropy(int i) const {
  if (i < 0 || i >= scan_n_) return 0.0f;
  return scan_mean_[static_cast<size_t>(i)];
}

bool Explorer::pop_transition(Transition& out) {
  if (ring_count_ == 0) return false;
  out = ring_[static_cast<size_t>(ring_head_)];
  ring_head_ = (ring_head_ + 1) % kTransitionRing;
  --ring_count_;
  return true;
}

void Explorer::enter(State s, Reason r, int64_t t_us) {
  Transition tr{t_us, state_, s, r};
  if (ring_count_ == kTransitionRing) {  // full: drop the oldest
    ring_head_ = (ring_head_ + 1) % kTransitionRing;
    --ring_count_;
    ++stats_.dropped_transitions;
  }
  ring_[static_cast<size_t>((ring_head_ + ring_count_) % kTransitionRing)] = tr;
  ++ring_count_;
  ++stats_.transitions;
  ++stats_.state_entries[static_cast<int>(s)];
  state_ = s;
  last_reason_ = r;
  state_t0_us_ = t_us;
  end_frames_ = 0;
  stall_since_us_ = -1;
  if (s == State::back_off) back_dir_chosen_ = false;
  if (s == State::recover) scan_ahead_ = r == Reason::wall_ahead;
  if (s == State::follow) {
    last_valid_us_ = t_us;      // the invalid-perception timer restarts in a new corridor
    end_head_ = end_n_ = 0;     // the perception restarts: so does the end check
    follow_s_ = 0.0;
    ahead_head_ = ahead_n_ = 0;  // the view has changed: the open-ahead test restarts
    end_skip_m_ = r == Reason::way_ahead_open ? static_cast<double>(cfg_.false_end_skip_m) : 0.0;
    const bool same_corridor = r == Reason::go_straight || r == Reason::way_ahead_open;
    // In a new corridor the first side probe waits until the robot is clear of the junction
    // it came from (rotating in place near its corners risks the footprint).
    travelled_ = same_corridor ? 0.0 : -static_cast<double>(cfg_.side_probe_first_m);
    if (!same_corridor) {
      cue_at_m_ = -1.0;         // a cue seen in the last corridor does not apply here
      corridor_fresh_ = true;   // the next settled sample restarts the corridor entropy
      prev_open_ = 0;
      reset_lateral();          // a new corridor: its centre line is unknown
    }
    close_frames_ = 0;
    mid_probe_ = false;
    // The perception restarts (and turns carry odometric scale errors): so does the anchor.
    pull_anchored_ = pulled_ = false;
    pull_n_ = 0;
    pull_m_ = 0.0;
    align_back_ = align_back_done_ = false;
  }
  if (s == State::recover) {
    ++stats_.recoveries;
    // A turn or scan that timed out was (in the closed loop) almost always held by the safety
    // layer next to a wall: scanning again on the spot times out again. Reverse first.
    if (r == Reason::turn_timeout) from_blocked_turn_ = true;
  }
}

float Explorer::elapsed_s(int64_t t_us) const {
  return static_cast<float>(static_cast<double>(t_us - state_t0_us_) * 1e-6);
}

void Explorer::start_turn(State s, double delta_ccw_rad, Reason r, int64_t t_us) {
  turn_goal_ = delta_ccw_rad;
  turned_ = 0.0;
  sampling_ = false;
  enter(s, r, t_us);
}

void Explorer::start_scan(Reason r, int64_t t_us) {
  scan_n_ = static_cast<int>(std::ceil(360.0f / cfg_.scan_step_deg - 1e-3f));
  if (scan_n_ > kScanBins) scan_n_ = kScanBins;
  for (int i = 0; i < scan_n_; ++i) {
    scan_sum_[static_cast<size_t>(i)] = 0.0f;
    scan_cnt_[static_cast<size_t>(i)] = 0;
    scan_mean_[static_cast<size_t>(i)] = 0.0f;
  }
  turned_ = 0.0;
  ++stats_.scans;
  enter(State::scan, r, t_us);
}

// Velocity to rotate the remaining angle (CCW radians).
Command Explorer::rotate(double remaining, float max_dps) const {
  const float max_w = max_dps * kDeg;
  float w = clampf(cfg_.turn_gain * static_cast<float>(remaining), -max_w, max_w);
  const float min_w = cfg_.min_turn_dps * kDeg;
  if (std::fabs(w) < min_w) w = remaining >= 0.0 ? min_w : -min_w;
  return {0.0f, w};
}

float Explorer::side_threshold() const {
  if (has_corridor_h_ && h_corridor_ - h_wall_ >= cfg_.open_min_gain_bits)
    return h_wall_ + cfg_.open_fraction * (h_corridor_ - h_wall_);
  return h_wall_ + cfg_.open_min_gain_bits;
}

bool Explorer::side_open(float h) const {
  return h >= side_threshold() && h - h_wall_ >= cfg_.open_min_gain_bits;
}

Command Explorer::limit(Command c, float dt) {
  const float vmax = cfg_.max_speed_mps;
  const float wmax = cfg_.max_turn_dps * kDeg;
  c.v_mps = clampf(std::isfinite(c.v_mps) ? c.v_mps : 0.0f, -vmax, vmax);
  c.w_radps = clampf(std::isfinite(c.w_radps) ? c.w_radps : 0.0f, -wmax, wmax);
  if (dt > 0.0f) {
    // Braking is allowed twice the acceleration.
    const bool braking_v = std::fabs(c.v_mps) < std::fabs(cmd_.v_mps);
    const float dv = cfg_.accel_mps2 * dt * (braking_v ? 2.0f : 1.0f);
    c.v_mps = clampf(c.v_mps, cmd_.v_mps - dv, cmd_.v_mps + dv);
    const bool braking_w = std::fabs(c.w_radps) < std::fabs(cmd_.w_radps);
    const float dw = cfg_.turn_accel_dps2 * kDeg * dt * (braking_w ? 2.0f : 1.0f);
    c.w_radps = clampf(c.w_radps, cmd_.w_radps - dw, cmd_.w_radps + dw);
  }
  return c;
}

Command Explorer::follow(const Input& in) {
  const Percept& p = in.percept;
  const int64_t t = in.t_us;
  const bool same_corridor = last_reason_ == Reason::go_straight || last_reason_ == Reason::way_ahead_open;
  const bool settling = elapsed_s(t) < (same_corridor ? 0.3f * cfg_.follow_settle_s : cfg_.follow_settle_s);
  const bool usable = p.valid && p.heading_valid;
  if (!usable) {
    const float inv = static_cast<float>(static_cast<double>(t - last_valid_us_) * 1e-6);
    if (inv > cfg_.invalid_recover_s) {
      enter(State::recover, Reason::perception_invalid, t);
      return {};
    }
    if (inv > cfg_.invalid_stop_s) return {};
    return {cmd_.v_mps, 0.0f};  // coast on the last speed for a moment
  }
  // Entropy facing down this corridor: the reference for "open" at its end.
  if (!settling && std::fabs(p.heading_deg) < 10.0f) {
    if (corridor_fresh_) {
      h_corridor_ = p.entropy;
      corridor_fresh_ = false;
      has_corridor_h_ = true;
      has_ahead_ref_ = false;
    } else if (p.entropy > h_corridor_) {
      h_corridor_ = p.entropy;
    }
    if (h_corridor_ > h_open_max_) h_open_max_ = h_corridor_;
    // The open-ahead reference: frames whose distance estimate does not say "wall close".
    if (!p.distance_valid || p.distance_m >= cfg_.open_ahead_ref_m) {
      if (!has_ahead_ref_ || p.entropy > h_ahead_ref_) h_ahead_ref_ = p.entropy;
      has_ahead_ref_ = true;
    }
  }
  if (!settling) push_ahead(p.entropy);
  const bool open_ahead = ahead_open();
  // One sample per 2 cm of travel (the ring then spans 1.3 m at any speed); in between the
  // newest sample takes the latest distance.
  if (p.distance_valid && std::isfinite(p.distance_m)) {
    const auto newest = static_cast<size_t>((end_head_ + kEndRing - 1) % kEndRing);
    if (end_n_ > 0 && std::fabs(follow_s_ - static_cast<double>(end_s_[newest])) < 0.02) {
      end_d_[newest] = p.distance_m;
    } else {
      end_s_[static_cast<size_t>(end_head_)] = static_cast<float>(follow_s_);
      end_d_[static_cast<size_t>(end_head_)] = p.distance_m;
      end_head_ = (end_head_ + 1) % kEndRing;
      if (end_n_ < kEndRing) ++end_n_;
    }
  }
  if (!settling) {
    if (p.distance_valid && p.distance_m <= cfg_.stop_distance_m) ++end_frames_;
    else end_frames_ = 0;
    const bool too_close = p.distance_valid && p.distance_m < cfg_.too_close_m;
    // Facing a wall closer than too_close_m the frame is nearly all wall: an entropy well above
    // the end walls seen so far (h_wall) says the short distance is wrong.
    const bool wall_close = too_close && !(open_ahead || not_wall_ahead());
    if (end_frames_ >= cfg_.end_confirm_frames && (open_ahead || (!wall_close && follow_s_ < end_skip_m_) ||
                                                   (too_close && !wall_close))) {
      // A short distance with the corridor's entropy ahead (or just after a stop that found the
      // way open): not an end. Drive on; the estimate is tested again frame by frame.
      if (end_frames_ == cfg_.end_confirm_frames) ++stats_.false_ends;
    } else if (end_frames_ >= cfg_.end_confirm_frames && (too_close || end_consistent())) {
      if (wall_close) {
        enter(State::recover, Reason::facing_wall, t);
      } else {
        ++stats_.ends;
        approach_m_ = static_cast<double>(p.distance_m - cfg_.turn_distance_m);
        back_x_ = in.odom.x_m;
        back_y_ = in.odom.y_m;
        if (approach_m_ > 0.02) {
          enter(State::approach, Reason::end_detected, t);
          return {cmd_.v_mps, 0.0f};
        }
        enter(State::stop_at_end, Reason::end_detected, t);
      }
      return {};
    }
    if (lateral_known()) {
      const float clearance = 0.5f * width_m_ - std::fabs(lat_m_) - cfg_.robot_half_width_m;
      close_frames_ = clearance < cfg_.side_clearance_m ? close_frames_ + 1 : 0;
      if (close_frames_ >= cfg_.close_confirm_frames) {
        enter(State::recover, Reason::too_close_to_wall, t);
        return {};
      }
    }
  }
  if (!settling && side_probe_point(in)) return {};
  float target_deg = 0.0f;
  if (lateral_known())
    target_deg = -clampf(cfg_.lateral_gain * (lat_m_ - keep_right_m()) / kDeg, -cfg_.max_lateral_heading_deg,
                         cfg_.max_lateral_heading_deg);
  // Heading to steer on: the perception's filtered heading, unless (fuse_odometry) it
  // disagrees with the odometric heading against the corridor axis of the snapped frame by
  // more than heading_agree_deg: then the odometric one (a burst of wrong estimates near a
  // junction must not steer the robot into a wall). Agreeing estimates keep the snapped
  // frame aligned (update_pose).
  float heading_deg = p.heading_deg;
  // Just after a turn the odometry carries the turn's scale error: the perception leads.
  // (Not after a side probe that went straight on: its turns were odometric and absolute
  // against the axis, and the heading there is often still pulled by the opening beside.)
  const bool fresh_corridor = !(same_corridor && cfg_.straight_keeps_frame) && elapsed_s(t) < cfg_.follow_settle_s + cfg_.heading_trust_s;
  if (cfg_.fuse_odometry && have_axis_ && !fresh_corridor &&
      !(std::fabs(p.heading_deg - odo_heading_deg()) < cfg_.heading_agree_deg)) {
    // While a cue probe is pending the disagreement is the opening's pull, not an odometric
    // error: no re-sync (it would steer the robot diagonally into the opening).
    if (++disagree_frames_ > cfg_.heading_resync_frames && cue_at_m_ < 0.0) {
      // A lasting disagreement: the odometric frame is wrong, not the perception. Re-sync.
      theta_off_ = wrap_pi(theta_off_ + static_cast<double>((odo_heading_deg() - p.heading_deg) * kDeg));
      disagree_frames_ = 0;
      pull_anchored_ = pulled_ = false;  // ... and the pull anchor restarts from it
      pull_n_ = 0;
    } else {
      heading_deg = odo_heading_deg();  // an outlier (or garbage): hold the odometric heading
      ++stats_.heading_outliers;
    }
  } else {
    disagree_frames_ = 0;
  }
  // A pulled frame (update_pull): the anchor's heading from odometry, whatever the snapped
  // frame says (it carries the turns' scale errors, several degrees after a side probe).
  if (pulled_) {
    heading_deg = anchor_heading_deg();
    ++stats_.pulled_frames;
  }
  // The heading pulled sideways: an opening lies ahead. Probe when the robot is beside it.
  if (cfg_.side_probe_interval_m > 0.0f && cfg_.side_cue_frames > 0 && disagree_frames_ == cfg_.side_cue_frames &&
      cue_at_m_ < 0.0)
    cue_at_m_ = path_m_ + static_cast<double>(cfg_.side_cue_ahead_m);
  const float err_deg = heading_deg - target_deg;
  Command c;
  c.w_radps = cfg_.heading_gain * err_deg * kDeg;  // turned right -> turn left (CCW)
  float frac = 1.0f;
  if (p.distance_valid && cfg_.slow_zone_m > 0.0f && !open_ahead)
    frac = clampf((p.distance_m - cfg_.stop_distance_m) / cfg_.slow_zone_m, cfg_.min_speed_frac, 1.0f);
  if (settling) frac = std::fmin(frac, 0.5f);
  const float align = 1.0f - std::fabs(err_deg) / cfg_.align_heading_deg;
  c.v_mps = cfg_.max_speed_mps * frac * clampf(align, 0.0f, 1.0f);
  // The align turn in place needs room for the footprint's corners: without it, reverse
  // straight (once per align episode, up to align_back_off_m) before turning.
  if (align > 0.0f) {
    align_back_ = align_back_done_ = false;
  } else if (cfg_.align_back_off_m > 0.0f && !align_back_done_) {
    if (!align_back_ && !in.room_to_rotate) {
      align_back_ = true;
      align_x_ = in.odom.x_m;
      align_y_ = in.odom.y_m;
      ++stats_.align_back_offs;
    }
    if (align_back_) {
      const double dx = in.odom.x_m - align_x_, dy = in.odom.y_m - align_y_;
      if (!in.room_to_rotate && std::sqrt(dx * dx + dy * dy) < static_cast<double>(cfg_.align_back_off_m))
        return {-cfg_.back_off_speed_mps, 0.0f};
      align_back_ = false;
      align_back_done_ = true;
    }
  }
  return c;
}

// At an end stop: the side to probe first. The branch memory's choice (the exit taken least
// often, then least recently, from this place; a known wall last), else the alternation.
void Explorer::choose_end_probe_order() {
  const bool alt_left = next_left_first_;
  next_left_first_ = !next_left_first_;
  left_first_ = alt_left;
  branch_place_ = -1;
  if (!cfg_.branch_memory) return;
  const bool known = branches_.find(static_cast<float>(est_x_), static_cast<float>(est_y_)) >= 0;
  branch_place_ = branches_.visit(static_cast<float>(est_x_), static_cast<float>(est_y_));
  if (!known || branch_place_ < 0) return;
  ++stats_.branch_revisits;
  const int fwd = dir_index(pose_theta());
  const int left = (fwd + 1) % 4, right = (fwd + 3) % 4;
  left_first_ = branches_.prefer(branch_place_, left, right, alt_left ? left : right) == left;
  if (left_first_ != alt_left) ++stats_.branch_reordered;
}

void Explorer::finish_probe_side(const Input& in) {
  const float h = sample_n_ > 0 ? sample_sum_ / static_cast<float>(sample_n_) : in.percept.entropy;
  if (mid_probe_) {
    finish_side_probe(in, h);
    return;
  }
  const double side = left_first_ ? 1.0 : -1.0;  // CCW sign of the first side
  const int facing = dir_index(pose_theta());
  branches_.note_probe(branch_place_, facing, side_open(h));
  if (side_open(h)) branches_.note_taken(branch_place_, facing);
  if (state_ == State::probe_first) {
    h_first_ = h;
    if (side_open(h)) {
      ++stats_.turns;
      enter(State::follow, Reason::first_side_open, in.t_us);
    } else {
      start_turn(State::probe_second, -side * kPi, Reason::first_side_closed, in.t_us);
    }
    return;
  }
  h_second_ = h;
  if (side_open(h)) {
    ++stats_.turns;
    enter(State::follow, Reason::second_side_open, in.t_us);
  } else {
    ++stats_.dead_ends;
    start_turn(State::turn_around, -side * kPi / 2.0, Reason::dead_end, in.t_us);
  }
}

void Explorer::finish_scan(const Input& in) {
  const int n = scan_n_;
  // Mean per bin; a bin no frame fell in takes the previous one (the first takes the last).
  int last_filled = -1;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (scan_cnt_[k] > 0) {
      scan_mean_[k] = scan_sum_[k] / static_cast<float>(scan_cnt_[k]);
      last_filled = i;
    }
  }
  if (last_filled < 0) {  // no valid frame in the whole turn
    enter(State::recover, Reason::perception_invalid, in.t_us);
    return;
  }
  float prev = scan_mean_[static_cast<size_t>(last_filled)];
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (scan_cnt_[k] > 0) prev = scan_mean_[k];
    else scan_mean_[k] = prev;
  }
  const float step = cfg_.scan_step_deg;
  auto bin_of = [&](float cw_deg) {
    int b = static_cast<int>(std::lround(cw_deg / step));
    b %= n;
    if (b < 0) b += n;
    return b;
  };
  // Mean entropy over +-half_deg around a clockwise angle.
  auto around = [&](float cw_deg, float half_deg) {
    const int r = static_cast<int>(half_deg / step);
    float s = 0.0f;
    for (int d = -r; d <= r; ++d) s += scan_mean_[static_cast<size_t>(bin_of(cw_deg + static_cast<float>(d) * step))];
    return s / static_cast<float>(2 * r + 1);
  };
  // The robot is past the full turn by (-turned_ - 2 pi): count that overshoot in.
  const double overshoot_cw = -turned_ - 2.0 * kPi;
  auto turn_to_cw = [&](float cw_deg, Reason r) {
    double delta = wrap_pi(-(static_cast<double>(cw_deg) * static_cast<double>(kDeg) - overshoot_cw));
    if (cfg_.scan_snap_to_axes && have_axis_) {  // corridors meet at right angles
      const double target = pose_theta() + delta;
      delta += wrap_pi(std::round(target / (kPi / 2.0)) * (kPi / 2.0) - target);
    }
    start_turn(State::turn, delta, r, in.t_us);
  };

  if (scan_for_junction_) {
    // At the end of a corridor: 0 = the end wall, 90 = right, 180 = where we came from,
    // 270 = left (clockwise from the stop heading).
    h_wall_ = around(0.0f, 10.0f);
    const bool left_pref = next_left_first_;
    next_left_first_ = !next_left_first_;
    const float first = left_pref ? 270.0f : 90.0f;
    const float second = left_pref ? 90.0f : 270.0f;
    if (cfg_.classify != nullptr) {
      std::array<float, 4> open{};
      int n_open = 0;
      if (cfg_.classify(cfg_.classify_ctx, scan_mean_.data(), n, step, open, n_open) && n_open >= 0 &&
          n_open <= 4) {
        // The open direction closest to the preferred side, excluding the way back.
        int best = -1;
        float best_d = 1e9f;
        for (int i = 0; i < n_open; ++i) {
          const float a = std::fmod(std::fmod(open[static_cast<size_t>(i)], 360.0f) + 360.0f, 360.0f);
          if (std::fabs(a - 180.0f) < 45.0f) continue;
          float d = std::fabs(a - first);
          if (d > 180.0f) d = 360.0f - d;
          if (d < best_d) { best_d = d; best = i; }
        }
        if (best >= 0) {
          ++stats_.turns;
          turn_to_cw(open[static_cast<size_t>(best)], Reason::scan_classified);
        } else {
          ++stats_.dead_ends;
          start_turn(State::turn_around, kPi, Reason::dead_end, in.t_us);
        }
        return;
      }
    }
    const float h1 = around(first, 10.0f), h2 = around(second, 10.0f);
    if (side_open(h1) || side_open(h2)) {
      ++stats_.turns;
      turn_to_cw(side_open(h1) ? first : second, Reason::scan_best_entropy);
    } else {
      ++stats_.dead_ends;
      start_turn(State::turn_around, kPi, Reason::dead_end, in.t_us);
    }
    return;
  }
  // Recovery: head for the highest (smoothed) entropy; on a plateau, for its middle.
  float best_h = -1.0f;
  for (int i = 0; i < n; ++i) best_h = std::fmax(best_h, around(static_cast<float>(i) * step, 2.0f * step));
  const float tie = best_h - 0.01f * std::fabs(best_h) - 1e-6f;
  int best_start = 0, best_len = 0;
  for (int i = 0; i < n; ++i) {  // longest circular run of bins at the maximum
    if (around(static_cast<float>(i) * step, 2.0f * step) < tie) continue;
    if (i > 0 && around(static_cast<float>(i - 1) * step, 2.0f * step) >= tie) continue;  // not a run start
    int len = 0;
    while (len < n && around(static_cast<float>(i + len) * step, 2.0f * step) >= tie) ++len;
    if (len > best_len) { best_len = len; best_start = i; }
  }
  if (best_len == 0) best_len = 1;
  float best_cw = (static_cast<float>(best_start) + 0.5f * static_cast<float>(best_len - 1)) * step;
  if (scan_ahead_) {
    // After a wall guard the robot was heading along the corridor, only steered 15-45 deg
    // off it: both ways along it look alike, and the one ahead is the one not yet explored.
    // The best direction of the front half wins when it is within scan_ahead_drop_bits of the
    // best overall.
    float front_h = -1.0f, front_cw = 0.0f;
    for (int i = 0; i < n; ++i) {
      const float cw = static_cast<float>(i) * step;
      if (cw > 90.0f && cw < 270.0f) continue;
      const float h = around(cw, 2.0f * step);
      if (h > front_h) { front_h = h; front_cw = cw; }
    }
    if (front_h >= best_h - cfg_.scan_ahead_drop_bits) best_cw = front_cw;
    scan_ahead_ = false;
  }
  turn_to_cw(best_cw, Reason::scan_best_entropy);
}

// The samples over the last end_check_m of travel show a wall that stays put: the distance
// estimate falls as the robot travels (least-squares slope of distance over travel near -1;
// a distance that drops beside a door and then stays does not). end_wall_tol_m bounds the
// slope's deviation from -1 (scaled: tol / end_check_m).
bool Explorer::end_consistent() const {
  if (cfg_.end_check_m <= 0.0f) return true;
  if (end_n_ < 5) return false;
  const int newest = (end_head_ + kEndRing - 1) % kEndRing;
  const double s_now = end_s_[static_cast<size_t>(newest)];
  double n = 0, ss = 0, sd = 0, sss = 0, ssd = 0, span = 0;
  for (int k = 0; k < end_n_; ++k) {
    const auto i = static_cast<size_t>((newest - k + kEndRing) % kEndRing);
    const double x = s_now - end_s_[i];
    if (x > static_cast<double>(cfg_.end_check_m)) break;
    const double d = end_d_[i];
    n += 1; ss += x; sd += d; sss += x * x; ssd += x * d;
    span = x;
  }
  if (n < 5 || span < 0.8 * static_cast<double>(cfg_.end_check_m)) return false;
  const double den = n * sss - ss * ss;
  if (den <= 0.0) return false;
  const double slope = (n * ssd - ss * sd) / den;  // d(distance)/d(travel back): +1 for a wall
  return std::fabs(slope - 1.0) <= static_cast<double>(cfg_.end_wall_tol_m / cfg_.end_check_m);
}

void Explorer::reset_lateral() {
  lat_m_ = width_m_ = 0.0f;
  lat_n_ = lat_reject_ = 0;
  lat_resync_sum_ = lat_resync_w_ = 0.0f;
  lat_since_m_ = 0.0;
  close_frames_ = 0;
}

// The lateral offset follow steers to: right of the centre line by as much as keeps the right
// wall keep_right_wall_m from the robot's centre (0 in corridors up to twice that wide), at
// most keep_right_max_m. A wide corridor is then swept on its right half going and on its other
// half coming back (coverage within 1 m: a 3 m corridor driven along its centre both ways
// leaves 0.5 m strips along both walls), and people have the left to pass.
float Explorer::keep_right_m() const {
  if (cfg_.keep_right_wall_m <= 0.0f || width_m_ < cfg_.keep_right_min_width_m) return 0.0f;
  return clampf(0.5f * width_m_ - cfg_.keep_right_wall_m, 0.0f, cfg_.keep_right_max_m);
}

bool Explorer::lateral_known() const {
  return lat_n_ >= cfg_.lateral_confirm && lat_since_m_ <= static_cast<double>(cfg_.lateral_hold_m);
}

// Predict by odometry (ds forward at heading_deg, > 0 turned right: the offset grows to the
// right), then correct with the frame's measurement when it is plausible.
void Explorer::update_lateral(const Input& in, double ds, float heading_deg) {
  if (lat_n_ > 0) {
    lat_m_ += static_cast<float>(ds * std::sin(static_cast<double>(heading_deg * kDeg)));
    lat_since_m_ += std::fabs(ds);
    if (lat_since_m_ > static_cast<double>(cfg_.lateral_hold_m)) reset_lateral();
  }
  const Percept& p = in.percept;
  if (!(p.valid && p.lateral_valid && std::isfinite(p.lateral_m) && std::isfinite(p.width_m))) return;
  if (p.width_m < cfg_.lateral_min_width_m || p.width_m > cfg_.lateral_max_width_m) return;
  if (std::fabs(p.lateral_m) > 0.5f * p.width_m - 0.5f * cfg_.robot_half_width_m) return;
  if (std::fabs(heading_deg) > cfg_.lateral_max_heading_deg) return;
  if (lat_n_ == 0) {
    lat_m_ = p.lateral_m;
    width_m_ = p.width_m;
    lat_n_ = 1;
    lat_since_m_ = 0.0;
    return;
  }
  // Before the estimate is established every measurement counts (mean of the first ones);
  // afterwards a gate rejects outliers (an opening beside the robot moves one boundary).
  const bool established = lat_n_ >= cfg_.lateral_confirm;
  if (established && std::fabs(p.lateral_m - lat_m_) > cfg_.lateral_gate_m) {
    lat_resync_sum_ += p.lateral_m;
    lat_resync_w_ += 1.0f;
    if (++lat_reject_ >= cfg_.lateral_resync_frames) {  // the estimate is the outlier
      lat_m_ = lat_resync_sum_ / lat_resync_w_;
      width_m_ = p.width_m;
      lat_n_ = 1;
      lat_reject_ = 0;
      lat_resync_sum_ = lat_resync_w_ = 0.0f;
      lat_since_m_ = 0.0;
    }
    return;
  }
  lat_reject_ = 0;
  lat_resync_sum_ = lat_resync_w_ = 0.0f;
  const float g = established ? cfg_.lateral_meas_gain : 1.0f / static_cast<float>(lat_n_ + 1);
  lat_m_ += g * (p.lateral_m - lat_m_);
  width_m_ += g * (p.width_m - width_m_);
  ++lat_n_;
  lat_since_m_ = 0.0;
}

float Explorer::odo_heading_deg() const {
  const double th = pose_theta();
  const double axis = std::round(th / (kPi / 2.0)) * (kPi / 2.0);
  return static_cast<float>(wrap_pi(axis - th) / static_cast<double>(kDeg));  // > 0: right of the axis
}

double Explorer::axis_correction() const {
  if (!have_axis_ || cfg_.probe_align_max_deg <= 0.0f) return 0.0;
  const double c = static_cast<double>(odo_heading_deg() * kDeg);  // > 0: right of the axis -> CCW
  const double m = static_cast<double>(cfg_.probe_align_max_deg * kDeg);
  return c > m ? m : (c < -m ? -m : c);
}

int Explorer::dir_index(double theta) const {
  const long k = std::lround(theta / (kPi / 2.0));
  return static_cast<int>(((k % 4) + 4) % 4);
}

void Explorer::update_pose(const Input& in) {
  const double dx = in.odom.x_m - odo_x_, dy = in.odom.y_m - odo_y_;
  odo_x_ = in.odom.x_m;
  odo_y_ = in.odom.y_m;
  if (!have_theta_) return;  // first step: nothing to integrate
  double ds = std::sqrt(dx * dx + dy * dy);
  if (!std::isfinite(ds) || ds > 1.0) ds = 0.0;  // odometry reset or garbage
  if (in.odom.v_mps < 0.0f) ds = -ds;
  const double th = pose_theta();
  est_x_ += ds * std::cos(th);
  est_y_ += ds * std::sin(th);
  const Percept& p = in.percept;
  // The lateral filter measures only while driving along the corridor (follow, approach,
  // the side-advance creep); it predicts from every motion.
  const bool along = state_ == State::follow || state_ == State::approach ||
                     (state_ == State::side_advance && (advance_phase_ == 1 || advance_phase_ == 4));
  const bool perc_heading = along && p.valid && p.heading_valid && std::fabs(p.heading_deg) < 25.0f;
  Input lin = in;
  if (!along) lin.percept.lateral_valid = false;
  const bool same_corr = last_reason_ == Reason::go_straight || last_reason_ == Reason::way_ahead_open;
  if (state_ == State::follow)
    update_pull(in, ds, elapsed_s(in.t_us) >= (same_corr ? 0.3f : 1.0f) * cfg_.follow_settle_s);
  else if (state_ == State::approach)
    update_pull(in, ds, true);
  // The prediction moves with the heading follow steers on: a pulled or rejected perceived
  // heading would move the predicted offset towards the opening's side, and the centring
  // term would then steer the robot into the other wall.
  float pred_deg = perc_heading ? p.heading_deg : odo_heading_deg();
  if (perc_heading && cfg_.lateral_on_steered) {
    const float e0 = elapsed_s(in.t_us);
    const bool fresh0 = !(same_corr && cfg_.straight_keeps_frame) && e0 < cfg_.follow_settle_s + cfg_.heading_trust_s;
    const bool rejected = cfg_.fuse_odometry && have_axis_ && !fresh0 &&
                          !(std::fabs(p.heading_deg - odo_heading_deg()) < cfg_.heading_agree_deg);
    pred_deg = pulled_ ? anchor_heading_deg() : (rejected ? odo_heading_deg() : p.heading_deg);
  }
  update_lateral(lin, ds, pred_deg);
  if (state_ == State::follow) {
    travelled_ += std::fabs(ds);
    path_m_ += std::fabs(ds);
    follow_s_ += ds;
    // Corridors meet at right angles: pull the odometric heading onto the nearest axis.
    // Only estimates that agree with odometry within heading_agree_deg pull it.
    const float e = elapsed_s(in.t_us);
    const bool same_corridor = last_reason_ == Reason::go_straight || last_reason_ == Reason::way_ahead_open;
    const bool fresh_corridor = !(same_corridor && cfg_.straight_keeps_frame) && e < cfg_.follow_settle_s + cfg_.heading_trust_s;
    if (!pulled_ && p.valid && p.heading_valid && std::fabs(p.heading_deg) < 10.0f && e >= cfg_.follow_settle_s &&
        (!have_axis_ || fresh_corridor || std::fabs(p.heading_deg - odo_heading_deg()) < cfg_.heading_agree_deg)) {
      const double axis = th + static_cast<double>(p.heading_deg * kDeg);
      const double nearest = std::round(axis / (kPi / 2.0)) * (kPi / 2.0);
      const double gain = static_cast<double>(cfg_.heading_snap_gain) * (fresh_corridor ? 3.0 : 1.0);
      theta_off_ = wrap_pi(theta_off_ + (gain > 1.0 ? 1.0 : gain) * wrap_pi(nearest - axis));
      if (++agree_frames_ >= 5) have_axis_ = true;
    }
  }
}

// The corridor axis this frame implies, theta_ + heading (raw odometric frame: the snapped
// frame's corrections do not move it), against a local anchor: the mean of the first
// pull_confirm_frames settled frames, then pulled along by pull_anchor_gain per agreeing frame.
void Explorer::update_pull(const Input& in, double ds, bool settled) {
  const Percept& p = in.percept;
  const bool was_pulled = pulled_;
  pulled_ = false;
  if (cfg_.pull_reject_deg <= 0.0f || !settled) {
    pull_anchored_ = false;
    pull_n_ = 0;
    return;
  }
  if (!(p.valid && p.heading_valid && std::isfinite(p.heading_deg))) return;
  // Beyond pull_max_deg the measures saturate at the frame's edge and stop following the
  // robot's rotation: no verdict, the last one holds (a pull that grew this far stays one).
  if (std::fabs(p.heading_deg) > cfg_.pull_max_deg) {
    if (was_pulled && pull_anchored_) {
      pull_m_ += std::fabs(ds);
      pulled_ = pull_m_ <= static_cast<double>(cfg_.pull_hold_m) && elapsed_pull_ok(in.t_us);
      if (!pulled_) {
        ++stats_.pull_resyncs;
        pull_anchored_ = false;
        pull_n_ = 0;
      }
    }
    return;
  }
  const double implied = theta_ + static_cast<double>(p.heading_deg * kDeg);
  if (!pull_anchored_) {
    if (std::fabs(p.heading_deg) > cfg_.pull_anchor_max_deg) return;  // only views along the corridor

    pull_axis_ = pull_n_ == 0 ? implied : pull_axis_ + wrap_pi(implied - pull_axis_) / static_cast<double>(pull_n_ + 1);
    if (++pull_n_ >= cfg_.pull_confirm_frames) pull_anchored_ = true;
    pull_m_ = 0.0;
    return;
  }
  const double dev = wrap_pi(implied - pull_axis_);
  if (std::fabs(dev) <= static_cast<double>(cfg_.pull_reject_deg * kDeg)) {
    pull_axis_ = wrap_pi(pull_axis_ + static_cast<double>(cfg_.pull_anchor_gain) * dev);
    pull_m_ = 0.0;
    return;
  }
  if (!was_pulled) pull_t0_us_ = in.t_us;
  pull_m_ += std::fabs(ds);
  if (pull_m_ > static_cast<double>(cfg_.pull_hold_m) || !elapsed_pull_ok(in.t_us)) {
    // A pull this long is no opening passing by: the anchor was the wrong one. Restart it.
    ++stats_.pull_resyncs;
    pull_anchored_ = false;
    pull_n_ = 0;
    return;
  }
  pulled_ = true;
}

bool Explorer::elapsed_pull_ok(int64_t t_us) const {
  return static_cast<double>(t_us - pull_t0_us_) * 1e-6 <= static_cast<double>(cfg_.pull_hold_s);
}

float Explorer::anchor_heading_deg() const {
  return static_cast<float>(wrap_pi(pull_axis_ - theta_) / static_cast<double>(kDeg));  // > 0: right of the axis
}

float Explorer::steer_heading_deg(const Percept& p) const { return pulled_ ? anchor_heading_deg() : p.heading_deg; }

int Explorer::find_place(double x, double y, double radius, bool with_open) const {
  int best = -1;
  double best_d = radius * radius;
  for (int i = 0; i < n_places_; ++i) {
    const Place& pl = places_[static_cast<size_t>(i)];
    if (with_open && pl.open == 0) continue;
    const double dx = x - pl.x, dy = y - pl.y, d = dx * dx + dy * dy;
    if (d <= best_d) { best_d = d; best = i; }
  }
  return best;
}

// Least-taken direction among straight on and the open sides (never back); ties at random.
int Explorer::choose_direction(const Place& pl, int fwd) {
  int best[3];
  int nb = 0;
  int best_count = 1 << 30;
  const int cand[3] = {fwd, (fwd + 1) % 4, (fwd + 3) % 4};
  for (int i = 0; i < 3; ++i) {
    const int d = cand[i];
    if (i > 0 && (pl.open & (1u << d)) == 0) continue;
    const int c = pl.taken[static_cast<size_t>(d)];
    if (c < best_count) { best_count = c; nb = 0; }
    if (c == best_count) best[nb++] = d;
  }
  rng_ = rng_ * 1664525u + 1013904223u;
  return best[(rng_ >> 16) % static_cast<uint32_t>(nb)];
}

// A side probe turns in place twice; too near a wall (a junction's corner, or off the centre
// line) the footprint's corners would sweep within a few centimetres of it (issue 4: minimum
// clearance 0.15 m). Then the probe point is passed on: the robot keeps following (and
// centring), and probes as soon as there is room; travelled_ keeps counting, so it is the
// next tick with room.
bool Explorer::room_for_side_probe(const Input& in) {
  if (in.room_to_rotate) {
    probe_deferred_ = false;
    return true;
  }
  if (!probe_deferred_) ++stats_.probes_deferred;  // once per probe point
  probe_deferred_ = true;
  return false;
}

// At an end stop, before the probe's turns in place: while the safety layer finds no room
// to turn (a corner beside or ahead of the footprint) and at most room_back_off_m, reverse
// straight (the safety layer checks the rear). True while reversing (c is the command); the
// stop's timer restarts when it ends, so the probe starts from standstill. Once per stop.
bool Explorer::make_room(const Input& in, Command& c) {
  if (!room_active_) {
    if (room_done_ || in.room_to_rotate || cfg_.room_back_off_m <= 0.0f) return false;
    room_active_ = true;
    room_x_ = in.odom.x_m;
    room_y_ = in.odom.y_m;
    room_t0_us_ = in.t_us;
    ++stats_.room_back_offs;
  }
  const double dx = in.odom.x_m - room_x_, dy = in.odom.y_m - room_y_;
  const float age = static_cast<float>(static_cast<double>(in.t_us - room_t0_us_) * 1e-6);
  if (in.room_to_rotate || std::sqrt(dx * dx + dy * dy) >= static_cast<double>(cfg_.room_back_off_m) ||
      age > cfg_.back_off_timeout_s) {
    room_active_ = false;
    room_done_ = true;
    state_t0_us_ = in.t_us;
    return false;
  }
  c = {-cfg_.back_off_speed_mps, 0.0f};
  return true;
}

bool Explorer::side_probe_point(const Input& in) {
  const Percept& p = in.percept;
  if (cfg_.side_probe_interval_m <= 0.0f) return false;
  const bool cue_due = cue_at_m_ >= 0.0 && path_m_ >= cue_at_m_;
  if (cue_due) cue_at_m_ = -1.0;
  if (p.distance_valid && p.distance_m < cfg_.side_probe_min_end_m && !ahead_open()) return false;
  if (!cue_due && travelled_ < static_cast<double>(cfg_.side_probe_interval_m)) return false;
  if (!room_for_side_probe(in)) {
    if (cue_due) cue_at_m_ = path_m_;  // the cue's probe stays due until there is room
    return false;
  }
  probe_gap_m_ = travelled_ > 0.0 ? travelled_ : 0.0;
  travelled_ = 0.0;
  cue_probe_ = cue_due;
  // Probed here before and both sides were walls: no need to stop again.
  // The radius is at most half the probe interval: the previous point of this pass never matches.
  const double radius = std::fmin(static_cast<double>(cfg_.side_memory_radius_m),
                                  0.5 * static_cast<double>(cfg_.side_probe_interval_m));
  const int k = find_place(est_x_, est_y_, radius, false);
  if (k >= 0 && places_[static_cast<size_t>(k)].open == 0 && places_[static_cast<size_t>(k)].probed != 0) {
    ++stats_.memory_hits;
    prev_open_ = 0;
    return false;
  }
  int slot = k;
  if (slot < 0) {
    if (n_places_ >= kSidePlaces) return false;  // memory full: no more side probes
    slot = n_places_++;
    places_[static_cast<size_t>(slot)] = Place{static_cast<float>(est_x_), static_cast<float>(est_y_), 0, 0, {}};
  }
  place_ = slot;
  ++stats_.side_probes;
  if (cue_due) ++stats_.cue_probes;
  cue_at_m_ = -1.0;
  enter(State::side_stop, cue_due ? Reason::opening_cue : Reason::probe_point, in.t_us);
  return true;
}

void Explorer::finish_side_probe(const Input& in, float h) {
  const double side = left_first_ ? 1.0 : -1.0;
  const bool open = h >= h_axis_ - cfg_.side_open_drop_bits;
  Place& pl = places_[static_cast<size_t>(place_)];
  const int facing = dir_index(pose_theta());
  pl.probed = static_cast<uint8_t>(pl.probed | (1u << facing));
  if (open) pl.open = static_cast<uint8_t>(pl.open | (1u << facing));
  else pl.open = static_cast<uint8_t>(pl.open & ~(1u << facing));
  if (state_ == State::probe_first) {
    this_open_ = static_cast<uint8_t>(open ? (1u << facing) : 0u);
    start_turn(State::probe_second, -side * kPi, open ? Reason::first_side_open : Reason::first_side_closed, in.t_us);
    return;
  }
  if (open) this_open_ = static_cast<uint8_t>(this_open_ | (1u << facing));
  // Openings seen for the first time on this pass (the previous probe point showed a wall
  // there): the robot is within side_probe_interval_m past the opening's near edge, so its
  // centre lies about side_advance_m further on. An opening already seen at the previous
  // point was decided there.
  const uint8_t fresh = static_cast<uint8_t>(this_open_ & ~prev_open_);
  prev_open_ = this_open_;
  const int fwd = (facing + (left_first_ ? 1 : 3)) % 4;  // facing the second side
  if (fresh != 0) {
    // Choice statistics are kept at the opening's estimated centre.
    const double ax = static_cast<double>(fwd) * kPi / 2.0;  // in the snapped frame
    const double cx = static_cast<double>(pl.x) + cfg_.side_advance_m * std::cos(ax);
    const double cy = static_cast<double>(pl.y) + cfg_.side_advance_m * std::sin(ax);
    int ck = find_place(cx, cy, static_cast<double>(cfg_.branch_match_radius_m), true);
    if (ck < 0 && n_places_ < kSidePlaces) {
      ck = n_places_++;
      places_[static_cast<size_t>(ck)] = Place{static_cast<float>(cx), static_cast<float>(cy), fresh, 0, {}};
    }
    Place tmp{};
    Place& c = ck >= 0 ? places_[static_cast<size_t>(ck)] : tmp;
    c.open = static_cast<uint8_t>(c.open | fresh);
    Place options = c;
    options.open = fresh;
    const int d = choose_direction(options, fwd);
    ++c.taken[static_cast<size_t>(d)];
    if (d != fwd) {
      ++stats_.side_turns;
      advance_sign_ = d == (fwd + 1) % 4 ? 1.0 : -1.0;
      advance_phase_ = 0;
      approach_m_ = static_cast<double>(cfg_.side_advance_m);
      s_along_ = 0.0;
      last_open_s_ = 0.0;
      centre_s_ = 0.0;
      centre_known_ = false;
      edge_steps_ = 0;
      // Rotate back to the axis first: from the second side that is +-pi/2.
      start_turn(State::side_advance, side * kPi / 2.0,
                 d == facing ? Reason::second_side_open : Reason::first_side_open, in.t_us);
      return;
    }
  }
  start_turn(State::turn, side * kPi / 2.0, Reason::go_straight, in.t_us);
}

// The reaction to a blocked path, at most once per blocked_retry_s. Forward motion blocked:
// remember the place just ahead, back off (blocked_back_off_m) and then treat the way ahead
// as an end (probe the sides, take an open one or turn back). A rotation blocked: back off and
// scan again. Reversing blocked too: what would follow the back-off, at once. True when the
// explorer reacted (the state changed).
bool Explorer::on_path_blocked(const Input& in, int64_t t) {
  if (blocked_react_us_ >= 0 &&
      static_cast<float>(static_cast<double>(t - blocked_react_us_) * 1e-6) < cfg_.blocked_retry_s)
    return false;
  const bool forward = state_ == State::follow || state_ == State::approach ||
                       (state_ == State::side_advance && (advance_phase_ == 1 || advance_phase_ == 4));
  const bool rotating = state_ == State::turn || state_ == State::turn_around || state_ == State::probe_first ||
                        state_ == State::probe_second || state_ == State::scan ||
                        (state_ == State::side_advance && (advance_phase_ == 0 || advance_phase_ == 2 ||
                                                           advance_phase_ == 3));
  const bool reversing = state_ == State::back_off;
  // A remembered place matters only ahead; a back-off the layer stops (something behind) ends
  // at once: its purpose, room, is not to be had.
  if (!in.path_blocked && !forward && !(reversing && in.path_stopped)) return false;
  if (!forward && !rotating && !reversing) return false;
  blocked_react_us_ = t;
  ++stats_.blocked;
  if (forward && (in.path_blocked || in.path_stopped)) {  // a stop of the layer, not a remembered place
    const double ahead = 0.6;  // the obstacle: about the stop distance beyond the footprint's front
    BlockedPlace& b = blocked_at_[static_cast<size_t>(blocked_next_)];
    b.x = in.odom.x_m + ahead * std::cos(in.odom.theta_rad);
    b.y = in.odom.y_m + ahead * std::sin(in.odom.theta_rad);
    b.t_us = t;
    blocked_next_ = (blocked_next_ + 1) % kBlockedPlaces;
  }
  if (state_ == State::side_advance) {
    side_advance_blocked(in, Reason::path_blocked, t);
    return true;
  }
  if (reversing) {  // the rear is blocked as well: go on without the back-off
    back_off_blocked(Reason::path_blocked, t);
    return true;
  }
  back_x_ = in.odom.x_m;
  back_y_ = in.odom.y_m;
  blocked_back_ = forward ? 1 : 2;
  if (cfg_.blocked_back_off_m <= 0.0f && forward) {
    blocked_back_ = 0;
    ++stats_.ends;
    blocked_stop_ = true;
    enter(State::stop_at_end, Reason::path_blocked, t);
    return true;
  }
  enter(State::back_off, Reason::path_blocked, t);
  return true;
}

// Following towards a place found blocked within blocked_memory_s: within blocked_radius_m
// and less than 35 degrees off the heading.
int Explorer::blocked_place_ahead(const Input& in, int64_t t) const {
  if (state_ != State::follow && state_ != State::approach) return -1;
  for (int i = 0; i < kBlockedPlaces; ++i) {
    const BlockedPlace& b = blocked_at_[static_cast<size_t>(i)];
    if (b.t_us < 0 || static_cast<float>(static_cast<double>(t - b.t_us) * 1e-6) > cfg_.blocked_memory_s) continue;
    const double dx = b.x - in.odom.x_m, dy = b.y - in.odom.y_m;
    const double d = std::sqrt(dx * dx + dy * dy);
    if (d > static_cast<double>(cfg_.blocked_radius_m) || d < 1e-6) continue;
    // The end the explorer sees lies at or before the place (from the camera, 0.15 m ahead
    // of the centre): the place is that wall, which following and the approach handle.
    const Percept& p = in.percept;
    if (p.valid && p.distance_valid && static_cast<double>(p.distance_m) + 0.15 <= d + 0.3) continue;
    const double cosb = (dx * std::cos(in.odom.theta_rad) + dy * std::sin(in.odom.theta_rad)) / d;
    if (cosb > 0.819) return i;  // cos 35 deg
  }
  return -1;
}

// A protective stop now, driving forward, with the end seen within blocked_seen_wall_m: the
// layer stopped the robot at the wall the explorer sees.
bool Explorer::stopped_at_seen_wall(const Input& in) const {
  if (!in.path_stopped || cfg_.blocked_seen_wall_m <= 0.0f) return false;
  const bool forward = state_ == State::follow || state_ == State::approach ||
                       (state_ == State::side_advance && (advance_phase_ == 1 || advance_phase_ == 4));
  const Percept& p = in.percept;
  return forward && p.valid && p.distance_valid && p.distance_m <= cfg_.blocked_seen_wall_m;
}

// The side advance creeps along the axis to an opening's centre: a blocked way bounds the
// opening. Searching its far edge (phase 1): the search ends here, and the robot drives (back)
// to the centre of what it found open; driving to the centre (phase 4): the centre is out of
// reach, the robot turns into the opening where it is.
void Explorer::side_advance_blocked(const Input& in, Reason why, int64_t t) {
  if (advance_phase_ == 1) {
    const double dx = in.odom.x_m - back_x_, dy = in.odom.y_m - back_y_;
    s_along_ += std::sqrt(dx * dx + dy * dy);
    const double near = -0.5 * static_cast<double>(cfg_.side_probe_interval_m);
    centre_s_ = 0.5 * (near + s_along_);
    centre_known_ = true;
    back_x_ = in.odom.x_m;
    back_y_ = in.odom.y_m;
    advance_phase_ = 4;
  } else {
    start_turn(State::turn, advance_sign_ * kPi / 2.0 + (axis_goal_ - turned_), why, t);
  }
}

// A back-off whose rear is closed: go on without it.
void Explorer::back_off_blocked(Reason why, int64_t t) {
  const uint8_t was = blocked_back_;
  blocked_back_ = 0;
  if (was == 1 || was == 3) {
    if (was == 1) ++stats_.ends;
    blocked_stop_ = true;
    enter(State::stop_at_end, why, t);
  } else {
    scan_for_junction_ = false;
    start_scan(why, t);
  }
}

// The wall guard (ExplorerConfig::sonar_guard_m): the sonars see the path of the command about
// to go out closed (translating: within the guard distance; rotating in place: the sweep).
// Guard::stop: the state changed and the command of this step is zero; Guard::brake: only the
// translation is zeroed (a slew remainder in a state that does not translate).
Explorer::Guard Explorer::on_wall_guard(const Input& in, const Command& cmd, int64_t t) {
  if (cfg_.sonar_guard_m <= 0.0f || cfg_.path_free == nullptr) return Guard::none;
  if (in.path_stopped || in.path_blocked) return Guard::none;  // the layer's own reaction
  const bool translating = std::fabs(cmd.v_mps) >= 0.01f;
  const bool rotating_state = state_ == State::turn || state_ == State::turn_around || state_ == State::probe_first ||
                              state_ == State::probe_second || state_ == State::scan ||
                              (state_ == State::side_advance && !(advance_phase_ == 1 || advance_phase_ == 4));
  if (!translating) {
    // A rotation in place whose sweep the sonars see closed (the layer would stop it: its
    // corners come within turn_margin of a wall): make room first, straight back (or ahead),
    // then do it again: at an end the probe starts over, elsewhere a scan.
    if (!rotating_state || std::fabs(cmd.w_radps) < 1e-3f) return Guard::none;
    const float free_m = cfg_.path_free(cfg_.path_free_ctx, 0.0f, cmd.w_radps);
    if (!(free_m >= 0.0f) || free_m > 0.0f) return Guard::none;
    ++stats_.wall_guards;
    ++stats_.rotation_guards;
    const bool probing = state_ == State::probe_first || state_ == State::probe_second ||
                         state_ == State::turn || state_ == State::turn_around;
    back_x_ = in.odom.x_m;
    back_y_ = in.odom.y_m;
    blocked_back_ = probing ? 3 : 4;
    enter(State::back_off, Reason::wall_ahead, t);
    return Guard::stop;
  }
  const bool forward = cmd.v_mps > 0.0f;
  const bool advancing = state_ == State::side_advance && (advance_phase_ == 1 || advance_phase_ == 4);
  // A back-off is guarded in its own direction; the slew limit's remainder of the motion
  // before it (forward, entered at speed) is braked below, not taken for a closed rear.
  const bool backing = state_ == State::back_off && (!back_dir_chosen_ || forward == (back_dir_ > 0.0f));
  const bool guarded = (forward && (state_ == State::follow || state_ == State::approach)) || advancing || backing;
  const float free_m = cfg_.path_free(cfg_.path_free_ctx, cmd.v_mps, cmd.w_radps);
  if (!(free_m >= 0.0f) || free_m >= cfg_.sonar_guard_m) return Guard::none;
  if (!guarded) {  // the slew limit's remainder of an earlier motion (a turn begun while reversing)
    ++stats_.wall_brakes;
    return Guard::brake;
  }
  ++stats_.wall_guards;
  if (advancing) {
    side_advance_blocked(in, Reason::wall_ahead, t);
  } else if (backing) {
    back_off_blocked(Reason::wall_ahead, t);
  } else {
    const Percept& p = in.percept;
    const float lim = cfg_.sonar_guard_axis_deg;
    const bool aligned = std::fabs(odo_heading_deg()) <= lim &&
                         (!(p.valid && p.heading_valid) || std::fabs(p.heading_deg) <= lim);
    if (aligned) {  // the corridor's end, seen by the sonars before the camera
      ++stats_.ends;
      ++stats_.wall_guard_ends;
      enter(State::stop_at_end, Reason::wall_ahead, t);
    } else {  // a side wall the robot was steered at: find the corridor again
      from_blocked_turn_ = !in.room_to_rotate;  // no room to turn: back off before the scan
      enter(State::recover, Reason::wall_ahead, t);
    }
  }
  return Guard::stop;
}

Command Explorer::step(const Input& in) {
  const int64_t t = in.t_us;
  float dt = last_t_us_ < 0 ? 0.0f : static_cast<float>(static_cast<double>(t - last_t_us_) * 1e-6);
  dt = clampf(dt, 0.0f, 0.5f);
  last_t_us_ = t;
  const double dtheta = have_theta_ ? wrap_pi(in.odom.theta_rad - theta_) : 0.0;
  theta_ = in.odom.theta_rad;
  turned_ += dtheta;  // CCW radians since the current turn or scan began
  update_pose(in);
  have_theta_ = true;
  const Percept& p = in.percept;
  if (p.valid && p.heading_valid) last_valid_us_ = t;

  Command c{};
  // The safety layer has held a protective stop too long (its bounded wait for something
  // that moves is over), or the robot follows towards a place found blocked a short while ago.
  // A remembered place is used once: a robot between two of them (a person ahead, a wall
  // behind) would otherwise turn back and forth between them without end.
  const int place = blocked_place_ahead(in, t);
  if ((in.path_blocked || stopped_at_seen_wall(in) || (state_ == State::back_off && in.path_stopped) || place >= 0) &&
      on_path_blocked(in, t)) {
    if (place >= 0 && !in.path_blocked && !in.path_stopped) blocked_at_[static_cast<size_t>(place)].t_us = -1;
    c = {};
  }
  switch (state_) {
    case State::startup: {
      valid_frames_ = (p.valid && p.heading_valid) ? valid_frames_ + 1 : 0;
      if (valid_frames_ >= cfg_.startup_valid_frames) {
        if (p.distance_valid && p.distance_m < cfg_.too_close_m) {
          enter(State::recover, Reason::facing_wall, t);
        } else if (p.distance_valid && p.distance_m <= cfg_.stop_distance_m) {
          ++stats_.ends;
          enter(State::stop_at_end, Reason::started_at_end, t);
        } else {
          enter(State::follow, Reason::perception_ready, t);
        }
      } else if (elapsed_s(t) > cfg_.startup_timeout_s) {
        enter(State::recover, Reason::startup_timeout, t);
      }
      break;
    }
    case State::follow:
      c = follow(in);
      break;
    case State::approach: {
      const double dx = in.odom.x_m - back_x_, dy = in.odom.y_m - back_y_;
      const bool there = std::sqrt(dx * dx + dy * dy) >= approach_m_ ||
                         (p.valid && p.distance_valid && p.distance_m <= cfg_.turn_distance_m);
      if (there) {
        enter(State::stop_at_end, Reason::at_turn_point, t);
      } else if (elapsed_s(t) > cfg_.stop_timeout_s + static_cast<float>(approach_m_) / cfg_.approach_speed_mps) {
        enter(State::stop_at_end, Reason::turn_timeout, t);
      } else {
        c.v_mps = cfg_.approach_speed_mps;
        // Near the end wall the perceived heading is pulled towards the junction's open side
        // (tens of degrees: the robot turned up to 90 deg while creeping 0.5 m and then probed
        // along the wrong axes): steer on the snapped odometric frame once it is aligned;
        // before that, on the perceived heading (or the pull anchor's, when pulled).
        if (have_axis_) {
          c.w_radps = cfg_.heading_gain * odo_heading_deg() * kDeg;
        } else if (p.valid && p.heading_valid) {
          c.w_radps = cfg_.heading_gain * steer_heading_deg(p) * kDeg;
          if (pulled_) ++stats_.pulled_frames;
        }
      }
      break;
    }
    case State::stop_at_end: {
      if (p.valid) { sample_sum_ += p.entropy; ++sample_n_; }
      const float e = elapsed_s(t);
      const bool still = std::fabs(in.odom.v_mps) < cfg_.stopped_speed_mps &&
                         std::fabs(in.odom.w_radps) < 3.0f * kDeg && std::fabs(cmd_.v_mps) < 1e-3f;
      if (room_active_ || (still && e >= 0.3f) || e > cfg_.stop_timeout_s) {
        if (make_room(in, c)) break;
        if (!((still && elapsed_s(t) >= 0.3f) || elapsed_s(t) > cfg_.stop_timeout_s)) break;  // after it: stop again
        const float h_ahead = sample_n_ > 0 ? sample_sum_ / static_cast<float>(sample_n_) : p.entropy;
        if (!blocked_stop_ && last_reason_ != Reason::started_at_end && cfg_.open_ahead_drop_bits > 0.0f &&
            has_ahead_ref_ && h_ahead >= h_ahead_ref_ - cfg_.open_ahead_drop_bits) {
          // Facing ahead the frame looks down the corridor, not at a wall: a false end.
          ++stats_.false_ends;
          --stats_.ends;
          enter(State::follow, Reason::way_ahead_open, t);
          break;
        }
        // Blocked by something in the corridor (not its end wall): the obstacle's entropy is
        // no wall reference; the last end wall's is kept when there is one.
        if (blocked_stop_ && h_wall_ > 0.0f) {
        } else if (sample_n_ > 0) {
          h_wall_ = sample_sum_ / static_cast<float>(sample_n_);
        } else {
          h_wall_ = p.entropy;
        }
        blocked_stop_ = false;
        if (cfg_.scan_at_junction) {
          scan_for_junction_ = true;
          start_scan(Reason::stopped, t);
        } else {
          choose_end_probe_order();
          start_turn(State::probe_first, (left_first_ ? kPi / 2.0 : -kPi / 2.0) + axis_correction(), Reason::stopped, t);
        }
      }
      break;
    }
    case State::side_stop: {
      if (p.valid) { sample_sum_ += p.entropy; ++sample_n_; }
      const float e = elapsed_s(t);
      const bool still = std::fabs(in.odom.v_mps) < cfg_.stopped_speed_mps &&
                         std::fabs(in.odom.w_radps) < 3.0f * kDeg && std::fabs(cmd_.v_mps) < 1e-3f;
      if ((still && e >= 0.3f) || e > cfg_.stop_timeout_s) {
        h_axis_ = sample_n_ > 0 ? sample_sum_ / static_cast<float>(sample_n_) : p.entropy;
        mid_probe_ = true;
        left_first_ = next_left_first_;
        next_left_first_ = !next_left_first_;
        start_turn(State::probe_first, (left_first_ ? kPi / 2.0 : -kPi / 2.0) + axis_correction(), Reason::stopped, t);
      }
      break;
    }
    case State::side_advance: {
      // Phases: 0 rotate to the axis, 1 creep one step, 2 rotate to the side and sample,
      // 3 rotate back to the axis, 4 drive (either way) to the opening's centre.
      const double tol = static_cast<double>(cfg_.turn_tolerance_deg * kDeg);
      auto moved = [&] {
        const double dx = in.odom.x_m - back_x_, dy = in.odom.y_m - back_y_;
        return std::sqrt(dx * dx + dy * dy);
      };
      if (advance_phase_ == 0) axis_goal_ = turn_goal_;  // the corridor axis, in turned_ terms
      if (advance_phase_ == 0 || advance_phase_ == 3) {
        const double rem = turn_goal_ - turned_;
        if (std::fabs(rem) < tol) {
          back_x_ = in.odom.x_m;
          back_y_ = in.odom.y_m;
          if (cfg_.side_edge_step_m <= 0.0f && !centre_known_) {  // no edge search: fixed advance
            centre_known_ = true;
            centre_s_ = static_cast<double>(cfg_.side_advance_m);
          }
          advance_phase_ = centre_known_ ? 4 : 1;
        } else {
          c = rotate(rem, cfg_.max_turn_dps);
        }
      } else if (advance_phase_ == 1) {
        if (moved() >= static_cast<double>(cfg_.side_edge_step_m)) {
          s_along_ += moved();
          advance_phase_ = 2;
          sampling_ = false;
          turn_goal_ = axis_goal_ + advance_sign_ * kPi / 2.0;  // absolute: no error build-up
        } else {
          c.v_mps = cfg_.approach_speed_mps;
          if (p.valid && p.heading_valid) c.w_radps = cfg_.heading_gain * p.heading_deg * kDeg;
        }
      } else if (advance_phase_ == 2) {
        if (!sampling_) {
          const double rem = turn_goal_ - turned_;
          if (std::fabs(rem) < tol && std::fabs(in.odom.w_radps) < 5.0f * kDeg) {
            sampling_ = true;
            sample_t0_us_ = t;
            sample_sum_ = 0.0f;
            sample_n_ = 0;
          } else {
            c = rotate(rem, cfg_.max_turn_dps);
          }
        } else {
          if (p.valid) { sample_sum_ += p.entropy; ++sample_n_; }
          if (static_cast<float>(static_cast<double>(t - sample_t0_us_) * 1e-6) >= cfg_.probe_sample_s) {
            const float h = sample_n_ > 0 ? sample_sum_ / static_cast<float>(sample_n_) : p.entropy;
            const bool open = h >= h_axis_ - cfg_.side_open_drop_bits;
            ++edge_steps_;
            if (open) last_open_s_ = s_along_;
            if (!open || edge_steps_ >= cfg_.side_edge_max_steps) {
              // The opening lies between the wall->open transition (half an interval before
              // the first open point) and the open->wall one (half a step after the last open
              // point): the camera's field-of-view bias cancels in the middle.
              // The near edge: half way back to the previous probe point (at most half a
              // metre); a probe the opening cue placed is at the opening's near part.
              const double gap = probe_gap_m_ < 1.0 ? probe_gap_m_ : 1.0;
              const double near = cue_probe_ ? -0.5 * static_cast<double>(cfg_.side_edge_step_m) : -0.5 * gap;
              const double far = open ? s_along_ : 0.5 * (last_open_s_ + s_along_);
              centre_s_ = 0.5 * (near + far);
              centre_known_ = true;
            }
            advance_phase_ = 3;
            turn_goal_ = axis_goal_;
          }
        }
      } else {  // 4: drive to the centre along the axis
        const double target = centre_s_ - s_along_;
        if (moved() >= std::fabs(target) - 0.02) {
          start_turn(State::turn, advance_sign_ * kPi / 2.0 + (axis_goal_ - turned_), Reason::at_opening_centre, t);
          break;
        }
        c.v_mps = target >= 0.0 ? cfg_.approach_speed_mps : -cfg_.approach_speed_mps;
        if (target >= 0.0 && p.valid && p.heading_valid) c.w_radps = cfg_.heading_gain * p.heading_deg * kDeg;
      }
      if (elapsed_s(t) > cfg_.side_edge_timeout_s) enter(State::recover, Reason::turn_timeout, t);
      break;
    }
    case State::probe_first:
    case State::probe_second: {
      if (!sampling_) {
        const double rem = turn_goal_ - turned_;
        if (std::fabs(rem) < static_cast<double>(cfg_.turn_tolerance_deg * kDeg) &&
            std::fabs(in.odom.w_radps) < 5.0f * kDeg) {
          sampling_ = true;
          sample_t0_us_ = t;
          sample_sum_ = 0.0f;
          sample_n_ = 0;
        } else if (elapsed_s(t) > cfg_.turn_timeout_s) {
          enter(State::recover, Reason::turn_timeout, t);
        } else {
          c = rotate(rem, cfg_.max_turn_dps);
        }
      }
      if (sampling_) {
        if (p.valid) { sample_sum_ += p.entropy; ++sample_n_; }
        if (static_cast<float>(static_cast<double>(t - sample_t0_us_) * 1e-6) >= cfg_.probe_sample_s)
          finish_probe_side(in);
      }
      break;
    }
    case State::scan: {
      const double cw = -turned_;
      if (p.valid && cw >= 0.0) {
        const int b = static_cast<int>(cw / static_cast<double>(cfg_.scan_step_deg * kDeg));
        if (b >= 0 && b < scan_n_) {
          scan_sum_[static_cast<size_t>(b)] += p.entropy;
          ++scan_cnt_[static_cast<size_t>(b)];
        }
      }
      if (cw >= 2.0 * kPi) {
        finish_scan(in);
      } else if (elapsed_s(t) > cfg_.scan_timeout_s) {
        enter(State::recover, Reason::turn_timeout, t);
      } else {
        c = {0.0f, -cfg_.scan_turn_dps * kDeg};
      }
      break;
    }
    case State::turn:
    case State::turn_around: {
      const double rem = turn_goal_ - turned_;
      if (std::fabs(rem) < static_cast<double>(cfg_.turn_tolerance_deg * kDeg)) {
        enter(State::follow, last_reason_ == Reason::go_straight ? Reason::go_straight : Reason::turn_done, t);
      } else if (elapsed_s(t) > cfg_.turn_timeout_s) {
        enter(State::recover, Reason::turn_timeout, t);
      } else {
        c = rotate(rem, cfg_.max_turn_dps);
      }
      break;
    }
    case State::recover: {
      const float e = elapsed_s(t);
      const bool still = std::fabs(in.odom.v_mps) < cfg_.stopped_speed_mps &&
                         std::fabs(in.odom.w_radps) < 3.0f * kDeg && std::fabs(cmd_.v_mps) < 1e-3f &&
                         std::fabs(cmd_.w_radps) < 1e-3f;
      if ((still && e >= 0.3f) || e > cfg_.stop_timeout_s) {
        if ((from_stall_ || from_blocked_turn_) && cfg_.back_off_m > 0.0f) {
          back_x_ = in.odom.x_m;
          back_y_ = in.odom.y_m;
          enter(State::back_off, from_stall_ ? Reason::stalled : Reason::turn_blocked, t);
        } else {
          scan_for_junction_ = false;
          start_scan(Reason::recovered_stop, t);
        }
        from_stall_ = false;
        from_blocked_turn_ = false;
      }
      break;
    }
    case State::back_off: {
      if (!back_dir_chosen_) {
        back_dir_chosen_ = true;
        // Reverse, unless the sonars see the rear closed within the guard distance and the
        // front farther open: then the room is ahead (a robot wedged at a wall behind it, whose
        // rotation the layer holds, otherwise backs off into that wall for ever).
        back_dir_ = -1.0f;
        if (cfg_.path_free != nullptr && cfg_.sonar_guard_m > 0.0f) {
          const float rear = cfg_.path_free(cfg_.path_free_ctx, -cfg_.back_off_speed_mps, 0.0f);
          const float front = cfg_.path_free(cfg_.path_free_ctx, cfg_.back_off_speed_mps, 0.0f);
          if (rear >= 0.0f && rear < cfg_.sonar_guard_m && front > rear + 0.1f) back_dir_ = 1.0f;
        }
        if (back_dir_ > 0.0f) ++stats_.forward_back_offs;
      }
      const double dx = in.odom.x_m - back_x_, dy = in.odom.y_m - back_y_;
      const bool long_back = blocked_back_ == 1 || blocked_back_ == 2;  // room for a person to pass
      const float goal = long_back ? cfg_.blocked_back_off_m : cfg_.back_off_m;
      const float limit = long_back ? cfg_.back_off_timeout_s + goal / cfg_.back_off_speed_mps
                                             : cfg_.back_off_timeout_s;
      if (std::sqrt(dx * dx + dy * dy) >= static_cast<double>(goal) || elapsed_s(t) > limit) {
        if (blocked_back_ == 1 || blocked_back_ == 3) {  // forward was blocked: the way ahead counts as an end
          const bool probe_again = blocked_back_ == 3;  // a probe's turn the guard stopped: counted already
          if (!probe_again) ++stats_.ends;
          blocked_back_ = 0;
          blocked_stop_ = true;
          enter(State::stop_at_end, probe_again ? Reason::backed_off : Reason::path_blocked, t);
        } else {
          blocked_back_ = 0;
          scan_for_junction_ = false;
          start_scan(Reason::backed_off, t);
        }
      } else {
        c = {back_dir_ * cfg_.back_off_speed_mps, 0.0f};
      }
      break;
    }
  }

  // Stall: commanded forward motion the base does not make, or the base reports a stall.
  const bool moving_state = state_ == State::follow || state_ == State::approach || state_ == State::turn ||
                            state_ == State::turn_around || state_ == State::probe_first ||
                            state_ == State::probe_second || state_ == State::scan ||
                            state_ == State::side_advance;
  if (moving_state && !in.motion_inhibited) {
    const bool no_motion = cmd_.v_mps >= 0.1f && std::fabs(in.odom.v_mps) < cfg_.stall_speed_mps;
    if (in.base_stalled || no_motion) {
      if (stall_since_us_ < 0) stall_since_us_ = t;
      if (in.base_stalled ||
          static_cast<float>(static_cast<double>(t - stall_since_us_) * 1e-6) >= cfg_.stall_time_s) {
        from_stall_ = true;
        enter(State::recover, Reason::stalled, t);
        c = {};
      }
    } else {
      stall_since_us_ = -1;
    }
  }
  if ((state_ == State::stop_at_end || state_ == State::side_stop) && state_t0_us_ == t && !room_done_) {
    sample_sum_ = 0.0f;  // entering the stop: start sampling the end wall
    sample_n_ = 0;
  }
  if (state_ != State::stop_at_end) room_active_ = room_done_ = false;  // make_room: once per stop
  if (state_ == State::recover || (state_ == State::stop_at_end && !room_active_) || state_ == State::side_stop ||
      state_ == State::startup)
    c = {};
  cmd_ = limit(c, dt);
  // The wall guard judges the command about to go out; when it reacts, the robot stops now
  // (braking is the base's and the layer's business, not the slew limit's).
  const Guard g = on_wall_guard(in, cmd_, t);
  if (g == Guard::stop) cmd_ = {};
  else if (g == Guard::brake) cmd_.v_mps = 0.0f;
  return cmd_;
}

}  // namespace lrnav::explore
