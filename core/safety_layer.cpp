// SPDX-License-Identifier: MIT
#include "core/safety_layer.h"

#include <algorithm>
#include <cmath>

namespace lrnav {
namespace {
constexpr float kDegToRad = 0.017453292519943295f;
constexpr float kStepM = 0.02f;        // arc sampling step
constexpr float kStepRad = 0.0436f;    // 2.5 degrees for rotation in place
constexpr float kTurnSweepRad = 0.785f;  // rotation in place looks 45 degrees ahead
constexpr float kHysteresisM = 0.05f;
constexpr float kNoEchoRangeM = 5.0f;  // the P3-AT's sonar reach ("no echo" = nothing within it)
constexpr float kMinRangeM = 0.10f;    // nearer than this a sonar cannot see
constexpr float kCarveRelTol = 0.02f;  // range noise, relative (the simulated ring has 1 %)
}  // namespace

const char* safety_action_name(SafetyAction a) {
  switch (a) {
    case SafetyAction::pass: return "pass";
    case SafetyAction::slow: return "slow";
    case SafetyAction::stop: return "stop";
    case SafetyAction::hold: return "hold";
  }
  return "?";
}

const char* safety_reason_name(SafetyReason r) {
  switch (r) {
    case SafetyReason::none: return "none";
    case SafetyReason::sonar_obstacle: return "sonar obstacle";
    case SafetyReason::sonar_stale: return "sonar data stale or missing";
    case SafetyReason::vision_obstacle: return "vision obstacle";
    case SafetyReason::clearing: return "holding until the path is clear";
    case SafetyReason::starting: return "waiting for the first sonar readings";
    case SafetyReason::count_: break;
  }
  return "?";
}

void SafetyLayer::init(const SafetyConfig& cfg) {
  *this = SafetyLayer{};
  cfg_ = cfg;
  const float c = std::cos(std::max(0.0f, cfg_.sonar_half_cone_deg - cfg_.carve_cone_margin_deg) * kDegToRad);
  cos2_lim_ = c * c;
}

// A new reading of each transducer goes into its history, placed where it was taken: the
// transducer's mount transformed by the odometry pose of this call (the base task reads the
// ring and the odometry together, so a reading is at most one base tick older than its pose).
// Each new reading sees through the points of the other transducers' latest arcs inside its
// cone, and its own arc is checked against every reading in the history. Without odometry
// the readings cannot be placed relative to each other over time: nothing is seen through
// and the arcs are kept whole.
void SafetyLayer::remember(const SafetyInput& in) {
  if (in.odom_valid != odom_) {  // a change of frame: the old readings cannot be placed
    hist_ = {};
    hist_head_ = {};
    arc_ = {};
    poses_ = {};
    pose_head_ = -1;
  }
  odom_ = in.odom_valid;
  pose_x_ = odom_ ? in.odom_x_m : 0.0;
  pose_y_ = odom_ ? in.odom_y_m : 0.0;
  pose_th_ = odom_ ? in.odom_theta_rad : 0.0;
  if (odom_) {
    const int64_t pt = in.odom_t_us > 0 ? in.odom_t_us : in.t_us;
    if (pose_head_ < 0 || pt > poses_[static_cast<size_t>(pose_head_)].t_us) {
      pose_head_ = (pose_head_ + 1) % kPoses;
      poses_[static_cast<size_t>(pose_head_)] = {pt, pose_x_, pose_y_, pose_th_};
    }
  }
  const int ns = std::clamp(in.n_sonars, 0, kSafetyMaxSonars);
  const int np = std::clamp(cfg_.sonar_arc_points, 1, kMaxArcPoints);
  const float half = cfg_.sonar_half_cone_deg * kDegToRad;
  for (int i = 0; i < ns; ++i) {
    const SafetySonar& s = in.sonar[i];
    auto& h = hist_[static_cast<size_t>(i)];
    int& head = hist_head_[static_cast<size_t>(i)];
    if (s.t_us <= 0 || s.t_us == h[static_cast<size_t>(head)].t_us) continue;
    if (s.valid && !std::isfinite(s.range_m)) continue;  // a broken reading: not evidence
    head = (head + 1) % kHistory;
    Reading& r = h[static_cast<size_t>(head)];
    r.t_us = s.t_us;
    const Pose at = odom_ ? pose_at(s.t_us) : Pose{};
    const float c = static_cast<float>(std::cos(at.th)), sn = static_cast<float>(std::sin(at.th));
    r.x = static_cast<float>(at.x) + c * s.x_m - sn * s.y_m;
    r.y = static_cast<float>(at.y) + sn * s.x_m + c * s.y_m;
    const float hr = static_cast<float>(at.th) + s.heading_deg * kDegToRad;
    r.ch = std::cos(hr);
    r.sh = std::sin(hr);
    r.echo = s.valid;
    r.range = s.valid ? std::max(0.0f, s.range_m) : kNoEchoRangeM;
    r.reach = carving_range(i, head);
    Arc& a = arc_[static_cast<size_t>(i)];
    a.n = 0;
    if (r.echo) {
      for (int k = 0; k < np; ++k) {
        const float off = np == 1 ? 0.0f : -half + 2.0f * half * static_cast<float>(k) / static_cast<float>(np - 1);
        const float co = std::cos(off), so = std::sin(off);
        const size_t ku = static_cast<size_t>(k);
        a.x[ku] = r.x + r.range * (r.ch * co - r.sh * so);
        a.y[ku] = r.y + r.range * (r.sh * co + r.ch * so);
        a.seen_through_us[ku] = 0;
        if (!odom_) continue;
        for (int j = 0; j < kSafetyMaxSonars; ++j) {
          for (int m = 0; m < kHistory; ++m) {
            if (j == i && m == head) continue;
            const Reading& o = hist_[static_cast<size_t>(j)][static_cast<size_t>(m)];
            if (o.t_us > a.seen_through_us[ku] && sees_through(o, a.x[ku], a.y[ku])) a.seen_through_us[ku] = o.t_us;
          }
        }
      }
      a.n = np;
    }
    if (!odom_) continue;
    for (int j = 0; j < ns; ++j) {
      if (j == i) continue;
      Arc& b = arc_[static_cast<size_t>(j)];
      for (int k = 0; k < b.n; ++k) {
        const size_t ku = static_cast<size_t>(k);
        if (sees_through(r, b.x[ku], b.y[ku])) b.seen_through_us[ku] = std::max(b.seen_through_us[ku], r.t_us);
      }
    }
  }
}

SafetyLayer::Pose SafetyLayer::pose_at(int64_t t_us) const {
  if (pose_head_ < 0) return {t_us, pose_x_, pose_y_, pose_th_};
  Pose newer = poses_[static_cast<size_t>(pose_head_)];
  if (t_us >= newer.t_us) return newer;
  for (int k = 1; k < kPoses; ++k) {
    const Pose& older = poses_[static_cast<size_t>((pose_head_ + kPoses - k) % kPoses)];
    if (older.t_us < 0) return newer;  // older than the history: the oldest pose
    if (older.t_us <= t_us) {
      const double span = static_cast<double>(newer.t_us - older.t_us);
      const double f = span > 0.0 ? static_cast<double>(t_us - older.t_us) / span : 1.0;
      double dth = newer.th - older.th;
      while (dth > 3.141592653589793) dth -= 6.283185307179586;
      while (dth < -3.141592653589793) dth += 6.283185307179586;
      return {t_us, older.x + f * (newer.x - older.x), older.y + f * (newer.y - older.y), older.th + f * dth};
    }
    newer = older;
  }
  return newer;
}

// How far reading `slot` of transducer `sonar` saw free space. An echo: its range. No echo:
// the range of the transducer's reading before it (a single missed echo never sees farther
// than the echo before it; two misses in a row: the sensor's reach), none without one.
float SafetyLayer::carving_range(int sonar, int slot) const {
  const auto& h = hist_[static_cast<size_t>(sonar)];
  const Reading& r = h[static_cast<size_t>(slot)];
  if (r.echo) return r.range;
  const Reading& prev = h[static_cast<size_t>((slot + kHistory - 1) % kHistory)];
  if (prev.t_us <= 0 || prev.t_us >= r.t_us) return 0.0f;
  return prev.echo ? prev.range : kNoEchoRangeM;
}

// True when a point (odometry frame) lay inside the cone of reading r (narrowed by the
// margin), nearer than the free space it saw by the tolerance: r would have returned an echo
// from anything there.
bool SafetyLayer::sees_through(const Reading& r, float px, float py) const {
  if (r.t_us <= 0 || r.reach <= 0.0f) return false;
  const float dx = px - r.x, dy = py - r.y;
  const float d2 = dx * dx + dy * dy;
  const float lim = r.reach - cfg_.carve_tolerance_m - kCarveRelTol * r.reach;
  if (lim <= kMinRangeM || d2 > lim * lim || d2 < kMinRangeM * kMinRangeM) return false;
  const float along = dx * r.ch + dy * r.sh;
  return along > 0.0f && along * along >= cos2_lim_ * d2;
}

// Obstacle points in the body frame that matter for travel direction dir (+1 forward,
// -1 reverse, 0 rotation). A stale or invalid sonar contributes a point at its transducer,
// i.e. an obstacle touching the robot on that side.
int SafetyLayer::collect_obstacles(const SafetyInput& in, float dir, std::array<Obstacle, kMaxObstacles>& obs) const {
  int n = 0;
  const int ns = std::clamp(in.n_sonars, 0, kSafetyMaxSonars);
  // The whole ring silent (the link delivers no sonar data): an obstacle all round.
  int64_t newest = 0;
  for (int i = 0; i < ns; ++i) newest = std::max(newest, in.sonar[i].t_us);
  if (ns > 0 && (newest <= 0 || in.t_us - newest > cfg_.ring_stale_us)) {
    obs[n++] = {0.0f, 0.0f, SafetyReason::sonar_stale, -1};  // inside the footprint: free distance 0
    return n;
  }
  const float pc = static_cast<float>(std::cos(pose_th_)), ps = static_cast<float>(std::sin(pose_th_));
  const float ox = static_cast<float>(pose_x_), oy = static_cast<float>(pose_y_);
  for (int i = 0; i < ns; ++i) {
    const SafetySonar& s = in.sonar[i];
    const float cx = std::cos(s.heading_deg * kDegToRad);
    // Only transducers that look where we are going (any, when rotating).
    if (dir > 0 && cx < -0.2f) continue;
    if (dir < 0 && cx > 0.2f) continue;
    const bool stale = s.t_us <= 0 || in.t_us - s.t_us > cfg_.sonar_stale_us || (s.valid && !std::isfinite(s.range_m));
    if (stale) {
      obs[n++] = {s.x_m, s.y_m, SafetyReason::sonar_stale, static_cast<int8_t>(i)};
      continue;
    }
    if (!s.valid) continue;  // no echo within range: clear
    const Reading& r = hist_[static_cast<size_t>(i)][static_cast<size_t>(hist_head_[static_cast<size_t>(i)])];
    const Arc& a = arc_[static_cast<size_t>(i)];
    if (r.t_us != s.t_us || a.n == 0) {  // not in the history (cannot happen after remember()): the raw echo
      obs[n++] = {s.x_m + s.range_m * cx, s.y_m + s.range_m * std::sin(s.heading_deg * kDegToRad),
                  SafetyReason::sonar_obstacle, static_cast<int8_t>(i)};
      continue;
    }
    // The echo may come from anywhere on its arc; drop the points a recent reading saw
    // through. When every point is dropped the readings disagree (something moved, or a
    // reflection was missed): keep them all.
    const int first = n;
    for (int pass = 0; pass < 2 && n == first; ++pass) {
      for (int k = 0; k < a.n; ++k) {
        const size_t ku = static_cast<size_t>(k);
        const int64_t seen = a.seen_through_us[ku];
        if (pass == 0 && seen > 0 && in.t_us - seen <= cfg_.sonar_memory_us) continue;
        const float dx = a.x[ku] - ox, dy = a.y[ku] - oy;
        obs[n++] = {pc * dx + ps * dy, -ps * dx + pc * dy, SafetyReason::sonar_obstacle, static_cast<int8_t>(i)};
      }
    }
  }
  if (in.vision_valid && dir > 0 && std::isfinite(in.vision_free_m)) {
    float d = std::max(0.0f, in.vision_free_m);
    if (cfg_.require_sonar) d = std::max(d, cfg_.stop_distance_m + cfg_.vision_floor_margin_m);
    obs[n++] = {cfg_.footprint_length_m * 0.5f + d, 0.0f, SafetyReason::vision_obstacle, -1};
  }
  return n;
}

// Distance the footprint can travel along the commanded motion before touching an
// obstacle point; for rotation in place, an equivalent arc length at the footprint's corner.
float SafetyLayer::free_distance(const SafetyInput& in, SafetyReason& reason, int8_t& sonar,
                                 float& sonar_free, bool& sonar_stale) const {
  reason = SafetyReason::none;
  sonar = -1;
  sonar_free = cfg_.lookahead_m;
  sonar_stale = false;
  const float v = in.v_mps, w = in.w_radps;
  const float hl = cfg_.footprint_length_m * 0.5f, hw = cfg_.footprint_width_m * 0.5f;
  const bool rotating = std::fabs(v) < 0.01f;
  if (rotating && std::fabs(w) < 1e-3f) return cfg_.lookahead_m;  // standing still
  const float dir = rotating ? 0.0f : (v > 0 ? 1.0f : -1.0f);
  std::array<Obstacle, kMaxObstacles> obs{};
  const int n = collect_obstacles(in, dir, obs);
  if (n == 0) {
    if (cfg_.require_sonar && in.n_sonars <= 0 && !in.vision_valid) {  // sonars required, none reported
      reason = SafetyReason::sonar_stale;
      sonar_free = 0.0f;
      sonar_stale = true;
      return 0.0f;
    }
    return cfg_.lookahead_m;
  }
  // Pose of the robot after travelling s along the command; obstacle points are expressed
  // in that pose and tested against the footprint rectangle.
  const float corner = std::sqrt(hl * hl + hw * hw);
  const int steps = rotating ? static_cast<int>(kTurnSweepRad / kStepRad) : static_cast<int>(cfg_.lookahead_m / kStepM);
  float best = cfg_.lookahead_m;
  bool sonar_hit = false;
  for (int k = 0; k <= steps; ++k) {
    float px, py, th, s;
    if (rotating) {
      th = (w > 0 ? 1.0f : -1.0f) * kStepRad * static_cast<float>(k);
      px = py = 0;
      s = std::fabs(th) * corner;
    } else {
      s = kStepM * static_cast<float>(k);
      const float sd = dir * s;
      const float kappa = w / v;  // curvature, signed with the direction of travel
      th = kappa * sd;
      if (std::fabs(kappa) < 1e-4f) {
        px = sd;
        py = 0;
      } else {
        px = std::sin(th) / kappa;
        py = (1.0f - std::cos(th)) / kappa;
      }
    }
    const float c = std::cos(th), sn = std::sin(th);
    for (int i = 0; i < n; ++i) {
        const float dx = obs[i].x - px, dy = obs[i].y - py;
      const float lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
      const float margin = rotating ? cfg_.turn_margin_m : 0.0f;
      const bool inside = std::fabs(lx) <= hl + margin && std::fabs(ly) <= hw + margin;
      if (inside && obs[i].reason != SafetyReason::vision_obstacle && !sonar_hit) {
        sonar_hit = true;  // the first step is the nearest: s grows with k
        sonar_free = s;
        sonar_stale = obs[i].reason == SafetyReason::sonar_stale;
      }
      if (inside) {
        if (s < best || reason == SafetyReason::none) {
          best = std::min(best, s);
          reason = obs[i].reason;
          sonar = obs[i].sonar;
        }
      }
    }
    if (reason != SafetyReason::none && sonar_hit) break;
  }
  if (rotating) {
    // For rotation the only question is whether the sweep is clear of turn_margin.
    sonar_free = sonar_hit ? 0.0f : cfg_.lookahead_m;
    return reason == SafetyReason::none ? cfg_.lookahead_m : 0.0f;
  }
  return best;
}

bool SafetyLayer::room_to_rotate(const SafetyInput& in, float margin_m) const {
  std::array<Obstacle, kMaxObstacles> obs{};
  const int n = collect_obstacles(in, 0.0f, obs);
  const float hl = cfg_.footprint_length_m * 0.5f, hw = cfg_.footprint_width_m * 0.5f;
  const float r = std::sqrt(hl * hl + hw * hw) + (std::isfinite(margin_m) ? std::max(0.0f, margin_m) : 0.0f);
  for (int i = 0; i < n; ++i)
    if (obs[i].x * obs[i].x + obs[i].y * obs[i].y < r * r) return false;
  return true;
}

float SafetyLayer::sonar_free_ahead(const SafetyInput& in, float max_m) const {
  SafetyInput sonar_only = in;
  sonar_only.vision_valid = false;
  std::array<Obstacle, kMaxObstacles> obs{};
  const int n = collect_obstacles(sonar_only, 1.0f, obs);
  const float hl = cfg_.footprint_length_m * 0.5f, hw = cfg_.footprint_width_m * 0.5f;
  float best = std::isfinite(max_m) ? std::max(0.0f, max_m) : 0.0f;
  for (int i = 0; i < n; ++i) {
    if (obs[i].reason == SafetyReason::sonar_stale) return 0.0f;  // cannot tell
    if (std::fabs(obs[i].y) > hw || obs[i].x < 0.0f) continue;    // beside or behind the path
    best = std::min(best, std::max(0.0f, obs[i].x - hl));
  }
  return best;
}

float SafetyLayer::sonar_free_along(const SafetyInput& in) const {
  SafetyInput q = in;
  q.vision_valid = false;
  q.v_mps = std::isfinite(in.v_mps) ? std::clamp(in.v_mps, -cfg_.max_speed_mps, cfg_.max_speed_mps) : 0.0f;
  q.w_radps = std::isfinite(in.w_radps) ? in.w_radps : 0.0f;
  SafetyReason reason;
  int8_t source = -1;
  float sonar_free = 0.0f;
  bool stale = false;
  (void)free_distance(q, reason, source, sonar_free, stale);
  return stale || !ring_complete_ ? -1.0f : sonar_free;
}

uint32_t SafetyLayer::interventions() const {
  uint32_t n = 0;
  for (uint32_t c : counts_) n += c;
  return n;
}

void SafetyLayer::record(int64_t t, SafetyAction a, SafetyReason r, float free_m) {
  const bool stopping = (a == SafetyAction::stop || a == SafetyAction::hold) && r != SafetyReason::starting;
  if (!stopping) {
    stopped_since_us_ = -1;
    blocked_reported_ = false;
  } else if (stopped_since_us_ < 0) {
    stopped_since_us_ = t;
  }
  if (path_blocked(t) && !blocked_reported_) {
    blocked_reported_ = true;
    ++blocked_;
  }
  if (a == last_action_) return;
  // One intervention per episode: pass -> slow/stop, or slow -> stop. The hold after a stop,
  // and a stop again from the hold (the obstacle still there), belong to the same stop.
  const bool counted = r != SafetyReason::starting &&
                       ((last_action_ == SafetyAction::pass && a != SafetyAction::pass) ||
                        (last_action_ == SafetyAction::slow && a == SafetyAction::stop));
  if (counted) ++counts_[static_cast<int>(r)];
  if (counted && a == SafetyAction::stop) ++stops_;
  const int idx = (ev_head_ + ev_count_) % kEventCapacity;
  events_[idx] = {t, a, r, free_m};
  if (ev_count_ < kEventCapacity) ++ev_count_;
  else ev_head_ = (ev_head_ + 1) % kEventCapacity;
  last_action_ = a;
}

int SafetyLayer::drain_events(SafetyEvent* out, int max) {
  int n = 0;
  while (ev_count_ > 0 && n < max) {
    out[n++] = events_[ev_head_];
    ev_head_ = (ev_head_ + 1) % kEventCapacity;
    --ev_count_;
  }
  return n;
}

SafetyOutput SafetyLayer::filter(const SafetyInput& in) {
  SafetyOutput out;
  float v = std::isfinite(in.v_mps) ? in.v_mps : 0.0f;
  float w = std::isfinite(in.w_radps) ? in.w_radps : 0.0f;
  v = std::clamp(v, -cfg_.max_speed_mps, cfg_.max_speed_mps);
  // Start-up: until every transducer has reported once (at most sonar_stale_us), hold still
  // without counting it; afterwards a silent transducer is an obstacle as usual.
  if (first_t_us_ < 0) first_t_us_ = in.t_us;
  remember(in);
  if (!ring_complete_) {
    bool all = in.n_sonars > 0;
    for (int i = 0; i < std::clamp(in.n_sonars, 0, kSafetyMaxSonars); ++i) all = all && in.sonar[i].t_us > 0;
    ring_complete_ = all || in.n_sonars <= 0 || in.t_us - first_t_us_ > cfg_.sonar_stale_us;
    if (!ring_complete_) {
      out.action = SafetyAction::hold;
      out.reason = SafetyReason::starting;
      record(in.t_us, out.action, out.reason, 0.0f);
      return out;
    }
  }
  SafetyInput q = in;
  q.v_mps = v;
  q.w_radps = w;
  SafetyReason reason;
  int8_t source = -1;
  float sonar_free = 0.0f;
  bool stale = false;
  const float free_m = free_distance(q, reason, source, sonar_free, stale);
  out.free_m = free_m;
  out.sonar_free_m = sonar_free;
  out.sonar = source;
  const bool rotating = std::fabs(v) < 0.01f;
  // While holding, the path counts as clear only beyond a small hysteresis, so that echo
  // noise around the stop distance does not toggle stop and hold.
  const float stop_at = cfg_.stop_distance_m + (holding_ ? kHysteresisM : 0.0f);
  const bool blocked = rotating ? (reason != SafetyReason::none) : (free_m < stop_at);

  if (blocked) {
    holding_ = true;
    clear_since_us_ = -1;
    out.action = SafetyAction::stop;
    out.reason = reason == SafetyReason::none ? SafetyReason::sonar_obstacle : reason;
    record(in.t_us, out.action, out.reason, free_m);
    return out;  // zero velocity
  }
  if (holding_) {
    if (clear_since_us_ < 0) clear_since_us_ = in.t_us;
    if (in.t_us - clear_since_us_ < cfg_.clear_hold_us) {
      out.action = SafetyAction::hold;
      out.reason = SafetyReason::clearing;
      record(in.t_us, out.action, out.reason, free_m);
      return out;
    }
    holding_ = false;
  }
  out.w_radps = w;
  out.v_mps = v;
  if (!rotating && free_m < cfg_.slow_distance_m) {
    const float span = std::max(1e-3f, cfg_.slow_distance_m - cfg_.stop_distance_m);
    const float lim = cfg_.max_speed_mps * std::clamp((free_m - cfg_.stop_distance_m) / span, 0.0f, 1.0f);
    if (std::fabs(v) > lim) {
      const float scale = lim / std::fabs(v);
      out.v_mps = v * scale;
      out.w_radps = w * scale;  // keep the arc: scale both
      out.action = SafetyAction::slow;
      out.reason = reason == SafetyReason::none ? SafetyReason::sonar_obstacle : reason;
    }
  }
  record(in.t_us, out.action, out.reason, free_m);
  return out;
}

}  // namespace lrnav
