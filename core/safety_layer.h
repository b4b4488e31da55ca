// SPDX-License-Identifier: MIT
// The protective layer between the explorer and the base (issue #10). Every velocity
// command passes through SafetyLayer::filter(); the explorer has no other path to the
// motors. It predicts the footprint along the commanded arc (or rotation in place), finds
// the free distance to the nearest sonar echo or vision obstacle in the direction of
// travel, and
//   - limits the speed linearly from max_speed at slow_distance down to 0 at stop_distance,
//   - stops (protective stop) below stop_distance from the footprint,
//   - treats stale or missing sonar data in the direction of travel as an obstacle (a
//     transducer silent for sonar_stale_us, or the whole ring silent for ring_stale_us),
//   - after a stop, holds until the path has been clear for clear_hold_us,
//   - reports a stop (with its hold) lasting blocked_after_us as a blocked path.
// A sonar reading with valid == false but a fresh time stamp is "no echo within range" (the
// Pioneer reports 5 m then): clear, not an obstacle. The vision cue (core/obstacle_cue.h)
// limits the speed; it stops the robot on its own only when the base has no sonars
// (require_sonar == false): with sonars its free distance is floored at stop_distance_m +
// vision_floor_margin_m, so a false vision detection slows the robot but never stops it.
// Body frame: x forward, y left, angles counter-clockwise (REP-103, like hal/base.h).
#pragma once

#include <array>
#include <cstdint>

namespace lrnav {

struct SafetyConfig {
  float footprint_length_m = 0.50f;  // Pioneer 3-AT
  float footprint_width_m = 0.49f;
  float stop_distance_m = 0.35f;     // protective stop below this free distance (from the footprint)
  float slow_distance_m = 1.20f;     // no speed limit above this free distance
  float turn_margin_m = 0.05f;       // clearance needed to rotate in place
  float max_speed_mps = 0.5f;
  float lookahead_m = 2.0f;          // how far along the arc obstacles are searched
  int64_t sonar_stale_us = 800000;   // a transducer silent this long counts as an obstacle
  int64_t ring_stale_us = 150000;    // no reading from any transducer this long: stop
  int64_t clear_hold_us = 1000000;   // resume only after the path was clear this long
  int64_t blocked_after_us = 8000000;  // a stop (and its hold) this long: path blocked
  float vision_floor_margin_m = 0.05f;
  bool require_sonar = true;         // false: a base without sonars, vision cue only
  float sonar_half_cone_deg = 15.0f;
  // The echo model (docs/safety.md, "Sonar echo geometry"): an echo at range r may come from
  // anywhere on the arc of radius r across the cone, sampled at sonar_arc_points points; a
  // point of the arc is dropped when another reading of the last sonar_memory_us (any
  // transducer, placed by odometry) had it inside its cone with an echo farther than it by
  // carve_tolerance_m: that reading saw through it. Without odometry only the latest reading
  // of each transducer is used, all at the current pose.
  int sonar_arc_points = 7;
  int64_t sonar_memory_us = 1000000;
  float carve_tolerance_m = 0.05f;
  float carve_cone_margin_deg = 2.5f;  // a carving cone counts this much narrower
};

inline constexpr int kSafetyMaxSonars = 16;

struct SafetySonar {
  float x_m = 0, y_m = 0, heading_deg = 0;  // transducer pose on the body
  float range_m = 0;
  int64_t t_us = 0;                         // 0 = never reported
  bool valid = false;                       // an echo; false with a fresh t_us = no echo (clear)
};

struct SafetyInput {
  int64_t t_us = 0;
  float v_mps = 0;      // the explorer's command
  float w_radps = 0;
  int n_sonars = 0;
  std::array<SafetySonar, kSafetyMaxSonars> sonar{};
  bool vision_valid = false;
  float vision_free_m = 0;  // free floor ahead seen by the vision cue (forward travel only)
  // Odometry pose (hal::Odometry, REP-103) at t_us: places each reading where it was taken.
  bool odom_valid = false;
  double odom_x_m = 0, odom_y_m = 0, odom_theta_rad = 0;
  int64_t odom_t_us = 0;  // when the pose was measured (the clock of the sonar time stamps)
};

enum class SafetyAction : uint8_t { pass, slow, stop, hold };
// starting: not every transducer has reported yet (start-up, at most sonar_stale_us): the
// layer holds without counting an intervention.
enum class SafetyReason : uint8_t { none, sonar_obstacle, sonar_stale, vision_obstacle, clearing, starting, count_ };

const char* safety_action_name(SafetyAction a);
const char* safety_reason_name(SafetyReason r);

struct SafetyOutput {
  float v_mps = 0;
  float w_radps = 0;
  SafetyAction action = SafetyAction::pass;
  SafetyReason reason = SafetyReason::none;
  float free_m = 0;     // free distance along the commanded path
  // The same from the sonars alone (the vision cue left out; stale transducers count): what
  // the explorer's wall guard reads (through sonar_free_along), so that a false vision
  // detection, which only slows the robot, does not turn it either.
  float sonar_free_m = 0;
  int8_t sonar = -1;    // the transducer whose echo (or silence) limited free_m; -1: none or vision
};

struct SafetyEvent {
  int64_t t_us = 0;
  SafetyAction action = SafetyAction::pass;
  SafetyReason reason = SafetyReason::none;
  float free_m = 0;
};

class SafetyLayer {
 public:
  void init(const SafetyConfig& cfg);
  SafetyOutput filter(const SafetyInput& in);

  // Counters of interventions (a transition into slow/stop/hold), by reason.
  uint32_t interventions(SafetyReason r) const { return counts_[static_cast<int>(r)]; }
  uint32_t protective_stops() const { return stops_; }
  uint32_t interventions() const;  // all reasons
  // True while the layer has been stopping or holding without a break for blocked_after_us.
  bool path_blocked(int64_t now_us) const {
    return stopped_since_us_ >= 0 && now_us - stopped_since_us_ >= cfg_.blocked_after_us;
  }
  uint32_t blocked_episodes() const { return blocked_; }
  // A query, no effect on filter(): whether the robot could turn in place by any angle with
  // every obstacle point (sonar echoes, stale transducers) at least margin_m outside the
  // circle its footprint's corners sweep. Rotating a 0.50 x 0.49 m footprint brings its
  // corners 0.105 m nearer to a wall alongside than its side, so a turn started 0.2 m from
  // a wall passes within 0.1 m of it (issue 4: the explorer starts no side probe without
  // room; filter() itself still checks only the commanded 45 degrees with turn_margin_m).
  bool room_to_rotate(const SafetyInput& in, float margin_m) const;
  // A query, no effect on filter(): how far the footprint could drive straight ahead before
  // touching an echo point of the sonars alone (the vision cue is left out), up to max_m; 0
  // when a forward transducer (or the whole ring) is stale. The vision cue's floor model
  // learns only while this covers the floor its image region sees (firmware/controller.cpp).
  float sonar_free_ahead(const SafetyInput& in, float max_m) const;
  // A query, no effect on filter(): SafetyOutput::sonar_free_m for the command in in (v_mps,
  // w_radps) and the readings as of the last filter(): how far the footprint can travel along
  // the command before touching what the sonars see (rotation in place: lookahead_m when the
  // sweep is clear, else 0); -1 (not known) when a stale transducer limits it or the ring has
  // not reported in full yet: that is the layer's own business. The explorer's wall guard.
  float sonar_free_along(const SafetyInput& in) const;
  // Takes in the readings and the odometry pose of in (what filter() does first; a reading
  // already taken in is not taken again), so that a query before the next filter() sees them.
  void observe(const SafetyInput& in) { remember(in); }
  SafetyAction last_action() const { return last_action_; }
  // Events since the last drain, oldest first; at most kEventCapacity are kept.
  static constexpr int kEventCapacity = 16;
  int drain_events(SafetyEvent* out, int max);
  const SafetyConfig& config() const { return cfg_; }

 private:
  static constexpr int kMaxArcPoints = 13;
  static constexpr int kHistory = 4;  // readings kept per transducer (~1.3 s at the P3-AT's rate)
  static constexpr int kMaxObstacles = kSafetyMaxSonars * kMaxArcPoints + 1;
  struct Obstacle { float x, y; SafetyReason reason; int8_t sonar; };
  // One sonar reading in odometry coordinates (the transducer's position and heading then).
  struct Reading {
    int64_t t_us = 0;  // 0 = empty
    float x = 0, y = 0, ch = 1, sh = 0;  // position, heading as cos/sin
    float range = 0;
    float reach = 0;   // how far it saw free space (carving_range at insertion)
    bool echo = false;
  };
  // The echo arc of a transducer's latest reading (odometry frame), and per point the time of
  // the newest reading that saw through it (0: none).
  struct Arc {
    std::array<float, kMaxArcPoints> x{}, y{};
    std::array<int64_t, kMaxArcPoints> seen_through_us{};
    int n = 0;
  };
  void remember(const SafetyInput& in);
  // The odometry pose at time t, interpolated in the last kPoses poses (the oldest or newest
  // beyond them): a reading is placed where the robot was when it was taken.
  struct Pose { int64_t t_us = -1; double x = 0, y = 0, th = 0; };
  static constexpr int kPoses = 16;
  Pose pose_at(int64_t t_us) const;
  float carving_range(int sonar, int slot) const;
  bool sees_through(const Reading& r, float px, float py) const;
  int collect_obstacles(const SafetyInput& in, float dir, std::array<Obstacle, kMaxObstacles>& obs) const;
  float free_distance(const SafetyInput& in, SafetyReason& reason, int8_t& sonar, float& sonar_free,
                      bool& sonar_stale) const;
  void record(int64_t t, SafetyAction a, SafetyReason r, float free_m);

  SafetyConfig cfg_{};
  SafetyAction last_action_ = SafetyAction::pass;
  bool holding_ = false;
  int64_t clear_since_us_ = -1;
  int64_t stopped_since_us_ = -1;   // start of the current stop/hold stretch
  bool blocked_reported_ = false;
  int64_t first_t_us_ = -1;
  bool ring_complete_ = false;
  uint32_t blocked_ = 0;
  std::array<uint32_t, static_cast<int>(SafetyReason::count_)> counts_{};
  uint32_t stops_ = 0;
  std::array<SafetyEvent, kEventCapacity> events_{};
  std::array<std::array<Reading, kHistory>, kSafetyMaxSonars> hist_{};  // per transducer, a ring
  std::array<int, kSafetyMaxSonars> hist_head_{};                        // slot of the latest reading
  std::array<Arc, kSafetyMaxSonars> arc_{};
  // The pose the history is expressed in, and the current one (odometry frame).
  double pose_x_ = 0, pose_y_ = 0, pose_th_ = 0;
  bool odom_ = false;
  std::array<Pose, kPoses> poses_{};
  int pose_head_ = -1;
  float cos2_lim_ = 1.0f;  // cos^2 of the carving half-cone
  int ev_head_ = 0, ev_count_ = 0;
};

}  // namespace lrnav
