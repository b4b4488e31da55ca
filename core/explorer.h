// SPDX-License-Identifier: MIT
// The exploration state machine of section 8.3 of the dissertation: drive down the centre of
// the corridor on the filtered heading, slow down near the end, stop at the end (1.5 m by
// default), probe the sides and choose the open one by frame entropy (an open corridor has a
// much higher entropy than a wall, chapter 6), turn 90 degrees towards it, turn 180 degrees
// at a dead end, and recover when facing a wall, too close to a wall or without valid
// perception for too long (stop, then rotate a full turn and head for the highest entropy).
//
// Conventions. Perception input: heading_deg > 0 means the robot is turned to the RIGHT of
// the corridor axis (clockwise seen from above); lateral_m > 0 means right of the centre line.
// Odometry and the output command follow REP-103 (hal/base.h): theta and w counter-clockwise.
// So a robot turned right (heading > 0) is corrected by a positive (CCW) w.
//
// A full clockwise turn of entropies can be handed to a junction classifier (chapter 6, see
// core/junction_classifier.h when present) through ExplorerConfig::classify; without one the
// explorer compares entropies itself. Every transition is recorded with its reason in a fixed
// ring that the firmware drains (pop_transition) and logs.
#pragma once

#include <array>
#include <cstdint>

#include "core/branch_memory.h"
#include "core/status.h"

namespace lrnav::explore {

enum class State : uint8_t {
  startup,        // waiting for valid perception
  follow,         // driving down the corridor
  approach,       // end detected: creeping on to the turn point (turn_distance_m)
  stop_at_end,    // braking at the end of the corridor
  side_stop,      // braking at a side-probe point in the middle of a corridor
  side_advance,   // an opening was found: creeping on to its estimated centre
  probe_first,    // turning 90 deg to the first side and sampling its entropy
  probe_second,   // turning to the other side (180 deg) and sampling
  scan,           // a full clockwise turn recording entropy per angle
  turn,           // turning to the chosen direction
  turn_around,    // 180 deg at a dead end
  recover,        // stopped after a fault (wall ahead, too close, perception lost, stall)
  back_off,       // reversing a short way after a stall
};
inline constexpr int kStateCount = 13;
const char* state_name(State s);

enum class Reason : uint8_t {
  none,
  perception_ready,      // startup: perception valid
  startup_timeout,       // startup: no valid perception within the timeout
  started_at_end,        // startup: the end is already within the stop distance
  end_detected,          // follow: distance to end <= stop distance
  at_turn_point,         // approach: reached turn_distance_m from the end wall
  stopped,               // stop_at_end: the base has stopped
  first_side_open,       // probe: the first side is open: continue there
  first_side_closed,     // probe: the first side is a wall: try the other
  second_side_open,      // probe: the second side is open
  dead_end,              // probe or scan: no side open: turn around
  scan_classified,       // scan: the classifier named the open directions
  scan_best_entropy,     // scan: heading for the highest entropy (no classifier)
  turn_done,             // turn/turn_around: reached the target angle
  turn_timeout,          // turn/turn_around/scan: took too long: recover
  facing_wall,           // follow/startup: the end is closer than too_close_m
  too_close_to_wall,     // follow: lateral clearance below the limit
  perception_invalid,    // no valid perception for longer than invalid_recover_s
  stalled,               // commanded motion but the base did not move (or reported a stall)
  recovered_stop,        // recover: stopped: scan for the corridor
  backed_off,            // back_off: reversed far enough: scan
  probe_point,           // follow: a side-probe point (side_probe_interval_m travelled)
  go_straight,           // side probe: no opening taken: back to the corridor axis
  at_opening_centre,     // side_advance: reached the estimated centre of the opening
  path_blocked,          // follow/approach: the safety layer held a protective stop too long
  way_ahead_open,        // stop_at_end: the entropy facing ahead is the corridor's: no end here
  turn_blocked,          // recover: the last turn or scan timed out (rotation held near a wall): back off first
  opening_cue,           // follow: the heading is pulled sideways (an opening beside the robot): probe now
  wall_ahead,            // the sonars see the commanded path closed within sonar_guard_m (before the layer stops)
};
const char* reason_name(Reason r);

// Perception as the explorer sees it (the controller fills it from PerceptionOutput).
struct Percept {
  bool valid = false;          // a usable frame was processed
  bool heading_valid = false;
  float heading_deg = 0.0f;    // filtered; > 0 turned right of the corridor axis
  bool distance_valid = false;
  float distance_m = 0.0f;     // to the end of the corridor
  float entropy = 0.0f;        // frame entropy, bits
  bool lateral_valid = false;  // optional centring cue
  float lateral_m = 0.0f;      // > 0 right of the centre line
  float width_m = 0.0f;        // corridor width, when lateral_valid
};

// Odometry in REP-103 (theta CCW), as hal::Odometry gives it.
struct Odom {
  double theta_rad = 0.0;
  float v_mps = 0.0f;
  float w_radps = 0.0f;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct Input {
  int64_t t_us = 0;
  Percept percept{};
  Odom odom{};
  bool base_stalled = false;   // stall or bumper bits from the base
  bool motion_inhibited = false;  // the watchdog holds the base: no stall detection
  bool path_blocked = false;      // the safety layer has held a protective stop too long
  // The robot can turn in place without its corners coming near a wall (the controller asks
  // the safety layer, SafetyLayer::room_to_rotate; true without sonars). No side probe
  // starts without it (room_for_side_probe).
  bool room_to_rotate = true;
  bool path_stopped = false;      // the safety layer stops or holds the robot now
};

struct Command {
  float v_mps = 0.0f;   // forward
  float w_radps = 0.0f; // counter-clockwise
};

// Junction classifier hook: entropy of n frames over a full clockwise turn, step_deg apart.
// Fills open_deg (clockwise from the first frame) and n_open; returns false when it cannot
// classify. The firmware adapts core/junction_classifier.h to this when it is built.
using ClassifyFn = bool (*)(void* ctx, const float* entropy, int n, float step_deg,
                            std::array<float, 4>& open_deg, int& n_open);

// Wall-guard hook: how far the footprint can travel along the command (v, w) before touching
// what the sonars see now (the safety layer's sonar-only free distance); < 0: not known (no
// sonars): the guard is off. The firmware points it at SafetyLayer::sonar_free_along.
using PathFreeFn = float (*)(void* ctx, float v_mps, float w_radps);

struct ExplorerConfig {
  // Limits (the command is always clamped to these).
  float max_speed_mps = 0.40f;
  float max_turn_dps = 90.0f;
  float accel_mps2 = 0.5f;            // command slew limit
  float turn_accel_dps2 = 300.0f;
  // Follow.
  float heading_gain = 1.5f;          // w [rad/s] per rad of heading error
  float lateral_gain = 0.6f;          // rad of target heading per m of lateral offset
  float max_lateral_heading_deg = 15.0f;
  float stop_distance_m = 1.5f;       // stop when the end is this close
  float turn_distance_m = 1.0f;       // after the stop distance, creep on to this distance
                                      // (the junction's centre in 1.8..3 m corridors)
  float approach_speed_mps = 0.15f;
  float slow_zone_m = 1.5f;           // slow down over this distance before the stop
  float min_speed_frac = 0.25f;       // slowest follow speed near the end, fraction of max
  float align_heading_deg = 25.0f;    // beyond this |heading| the robot turns in place
  int end_confirm_frames = 3;         // consecutive frames under the stop distance
  // End check by odometry: an end wall stays put while the robot approaches it, so the wall
  // position (distance travelled + distance estimate) of the samples over the last
  // end_check_m of travel must agree within end_wall_tol_m (a distance estimate that drops
  // beside a door or an opening does not). 0 = off: off by default, because in the simulated
  // worlds the distance estimate beyond ~3 m is too biased for the check to confirm real ends
  // reliably (docs/algorithms/explorer.md has the figures); 0.6 m / 0.36 m when enabled.
  float end_check_m = 0.0f;
  float end_wall_tol_m = 0.36f;
  // The way ahead is open (the entropy cue of chapter 6 against a false end: the distance
  // estimate can read 1-2.5 m with the end 6-10 m away, while the frame entropy facing a wall
  // 1.5-2 m away is 0.3-1.2 bits below the corridor's). While the mean entropy of the last
  // open_ahead_frames follow frames is within open_ahead_drop_bits of the corridor's maximum
  // (h_corridor; only frames whose distance estimate is at least open_ahead_ref_m or invalid
  // count, so a corridor entered facing a wall has no reference), a short distance is not an end: no end, no facing-wall recovery, no slow-down,
  // and side probes go on; at a stop the entropy facing ahead is tested the same way
  // (stop_at_end -> follow, Reason::way_ahead_open), and after that no end is accepted for
  // false_end_skip_m of travel. 0 = off (the default: with the production perception it
  // raised the mean coverage of the seven worlds only from 0.53 to 0.55, seed 1, and with
  // ground-truth distances it cost coverage on the built-in world, 0.85 -> 0.69, seed 2; see
  // docs/simulation.md); 0.30 is the tuned value. Independently, a facing-wall recovery needs a frame
  // that looks like a wall: a mean entropy ahead below h_wall + open_fraction * (the run's
  // highest corridor entropy - h_wall), h_wall being the entropy of the last real end wall
  // (also off with open_ahead_drop_bits = 0).
  float open_ahead_drop_bits = 0.0f;
  int open_ahead_frames = 8;
  float false_end_skip_m = 0.5f;
  float open_ahead_ref_m = 2.5f;      // the reference: this corridor's frames with distance >= this
  float follow_settle_s = 1.0f;       // after a turn: no end/wall decisions, low speed
  float too_close_m = 0.8f;           // end closer than this: facing a wall -> recover
  float side_clearance_m = 0.10f;     // footprint-to-wall gap (lateral cue) -> recover
  // Lateral cue (the three-line geometry's lateral position and width, section 7.2) as a
  // centring term: a one-state filter of the offset from the centre line, predicted by
  // odometry (the forward motion times the sine of the heading) and corrected by plausible
  // measurements only: width within [lateral_min_width_m, lateral_max_width_m], the robot
  // inside the corridor, heading within lateral_max_heading_deg, and (once established)
  // within lateral_gate_m of the prediction. lateral_confirm measurements establish it; a
  // lasting run of gated-out measurements (lateral_resync_frames) restarts it from them.
  float lateral_min_width_m = 1.3f;
  float lateral_max_width_m = 3.8f;
  float lateral_max_heading_deg = 12.0f;
  float lateral_gate_m = 0.35f;
  float lateral_meas_gain = 0.2f;     // blend of one accepted measurement
  int lateral_confirm = 6;
  int lateral_resync_frames = 20;
  float lateral_hold_m = 3.0f;        // without accepted measurements for this far: unknown
  float keep_right_wall_m = 1.0f;     // keep right: the right wall this far from the centre (0 = centre)
  float keep_right_max_m = 0.6f;      // ... by at most this much
  float keep_right_min_width_m = 2.7f;  // ... in corridors measured at least this wide
  int close_confirm_frames = 3;       // consecutive too-close frames before recovering
  float robot_half_width_m = 0.245f;
  float invalid_stop_s = 0.15f;       // perception invalid: stop translating after this
  float invalid_recover_s = 2.0f;     // ... and recover after this
  // Stop and probe.
  float stopped_speed_mps = 0.02f;
  float stop_timeout_s = 2.0f;
  float probe_sample_s = 0.3f;        // entropy sampling time at each probe angle
  float open_fraction = 0.6f;         // open: H >= H_wall + f * (H_corridor - H_wall)
  float open_min_gain_bits = 0.25f;   // ... and H - H_wall at least this
  bool probe_left_first = true;       // order of the first junction; alternates afterwards
  bool scan_at_junction = false;      // full 360 scan at each end (needs classify to pay off)
  // Side probes in the middle of corridors (an extension of section 8.3: the dissertation's
  // robot only turns at ends, so it never takes a side corridor it passes). 0 = off.
  float side_probe_interval_m = 3.0f;
  float side_probe_min_end_m = 3.0f;  // no side probe when the end is closer than this
  float side_probe_first_m = 1.0f;    // extra travel before the first probe in a new corridor
  float side_open_drop_bits = 0.15f;  // side open: H >= H(along the corridor) - this
  float side_advance_m = 0.5f;        // without the edge search: first open probe to the centre
  float side_edge_step_m = 0.4f;      // edge search: step between probes of the chosen side (0 = off)
  int side_edge_max_steps = 8;
  float side_edge_timeout_s = 90.0f;
  // No new probe this close to a point probed before with walls both sides (at most half of
  // side_probe_interval_m is used). 1.5 m: on a second pass the probe points fall anywhere
  // between the first pass' ones (odometry drifts metres over a loop), and with 0.5 m a pass
  // through a known corridor stopped every 3 m again (grid 0.60 -> 0.99 coverage, seed 1).
  float side_memory_radius_m = 1.5f;
  // Opening cue: near a side opening the perception's heading is pulled 10-50 deg towards it
  // for seconds (in the simulated worlds a disagreement with the odometric heading of more than
  // heading_agree_deg had an opening within 2.5 m ahead on 99 % of follow frames). After
  // side_cue_frames consecutive such frames a side probe is scheduled side_cue_ahead_m
  // further on (the opening's near part is about 1.8-2 m ahead at the cue's onset), so the
  // regular probes can be sparse. 0 = off.
  int side_cue_frames = 10;
  // Probe turns aim at the corridor axis of the snapped odometric frame, not at the heading the
  // robot happened to stop with (a probe begun 12 deg off the axis otherwise went straight on
  // 12 deg off it, into the opening's corner); corrections up to this angle; 0 = off. (Aligning
  // on the perceived heading instead, when it agreed with odometry, did no better.)
  float probe_align_max_deg = 20.0f;
  float side_cue_ahead_m = 2.0f;
  // Branch memory at ends (core/branch_memory.h): the side probed first at an end stop is the
  // exit taken least often (then least recently) from that place, a side found a wall there is
  // probed last; the alternation of probe_left_first decides only a tie. false: alternation only.
  bool branch_memory = true;
  float branch_match_radius_m = 2.0f; // an end stop this close to a remembered one is that place
  uint32_t seed = 0x9e3779b9u;        // tie-breaks between equally taken directions
  float heading_snap_gain = 0.01f;    // odometric heading pulled onto the corridor axes per frame (0.05 let
                                      // a slowly growing pull near an opening drag the frame along)
  float heading_agree_deg = 8.0f;     // only estimates this close to odometry pull it
  int heading_resync_frames = 150;    // disagreement lasting this long: trust the perception
  float heading_trust_s = 2.0f;       // after the settle time: perception leads, fast snap
  bool fuse_odometry = true;          // reject headings odometry contradicts (see follow)
  // After a side probe that went straight on, the odometric frame keeps leading (its turns were
  // odometric and absolute against the axis, and the perceived heading there is often still
  // pulled by the opening beside); false: the perception leads for heading_trust_s as after
  // any turn (the better choice with an unbiased heading, e.g. ground-truth perception).
  bool straight_keeps_frame = true;
  // Pull rejection (docs/algorithms/explorer.md, "Pulled heading"): corridors are straight, so
  // the corridor axis a frame implies (odometric yaw + perceived heading) stays put while the
  // robot follows. A local anchor of it (pull_anchor_gain per frame from agreeing frames, after
  // the settle time and pull_confirm_frames frames) flags a frame whose implied axis is more
  // than pull_reject_deg off as pulled (an opening beside or ahead drags the measures towards
  // it); while pulled, follow and approach steer on (and the lateral filter predicts with) the
  // anchor's heading from odometry, and the snapped frame ignores the frame. A pull lasting
  // pull_hold_m of travel restarts the anchor from the perception. 0 = off. On by default since
  // it met the approach steering of the branch memory (2026-12-14, 7 free worlds x seeds 1-3:
  // all three targets on 16 of 21 runs instead of 14, protective stops 55 -> 38;
  // docs/simulation.md "Defaults of 2026-12-14").
  float pull_reject_deg = 3.0f;
  float pull_anchor_gain = 0.03f;
  int pull_confirm_frames = 10;
  float pull_hold_m = 4.0f;
  float pull_hold_s = 5.0f;           // ... or of this long (turning in place travels nothing)
  float pull_max_deg = 20.0f;         // no verdict beyond this |heading| (the measures saturate)
  float pull_anchor_max_deg = 10.0f;  // the anchor starts only from frames within this
  // Follow's align turn in place (|heading error| > align_heading_deg) without room to rotate
  // (Input::room_to_rotate false): reverse straight up to this far first (back_off_speed_mps;
  // the safety layer checks the rear), then turn. 0 = off (turn at once): off by default, since
  // 0.3 m cost clearance elsewhere in the closed loop (seed 1, with pull rejection: minimum
  // clearance below 0.15 m on 3 of the 7 free worlds instead of 1; docs/algorithms/explorer.md).
  float align_back_off_m = 0.0f;
  // The lateral filter predicts the offset with the heading follow steers on (the pull anchor's
  // when pulled, odometry's when fuse_odometry rejects the perception) instead of the perceived
  // one. On with the pull rejection it belongs to (alone, without it, it cost the built-in
  // world's seed 3 coverage: 49.5 %).
  bool lateral_on_steered = true;
  // Turns.
  float turn_tolerance_deg = 3.0f;
  float turn_gain = 3.0f;             // w per rad of remaining angle
  float min_turn_dps = 8.0f;
  float turn_timeout_s = 12.0f;
  // Scan and recovery.
  float scan_turn_dps = 30.0f;
  float scan_step_deg = 3.0f;         // entropy bin width (the data sets use 3 deg)
  float scan_timeout_s = 30.0f;
  bool scan_snap_to_axes = false;     // recovery: head along the snapped axis nearest the best
  float stall_speed_mps = 0.03f;      // measured speed below this ...
  float stall_time_s = 1.0f;          // ... for this long while commanding >= 0.1 m/s: stall
  float back_off_m = 0.25f;
  float back_off_speed_mps = 0.10f;
  float back_off_timeout_s = 4.0f;
  // At an end stop without room to turn in place (Input::room_to_rotate false: a junction's
  // corner beside or ahead of the footprint), reverse up to this far (back_off_speed_mps,
  // back_off_timeout_s) before the probe's turns; 0 = off (make_room).
  float room_back_off_m = 0.4f;
  // A blocked path (Input::path_blocked: the safety layer has held a protective stop for
  // safety.blocked_after_s, the bounded wait for something that moves to pass): reverse this
  // far (the layer checks the rear) to give a waiting person room, then probe the sides and
  // take an open one or turn back; a rotation blocked that long backs off and scans again.
  // The blocked place (odometry, just ahead of the robot) is remembered for blocked_memory_s:
  // following towards it within blocked_radius_m reacts as a blocked path again at once.
  float blocked_back_off_m = 0.5f;
  float blocked_memory_s = 60.0f;
  float blocked_radius_m = 1.2f;
  float blocked_retry_s = 5.0f;       // at most one reaction per this long
  // A protective stop (Input::path_stopped) while driving forward with the end seen this
  // close (perceived distance, from the camera) is that wall: the reaction to a blocked path
  // follows at once, without the layer's wait for something that moves. 0 = off.
  float blocked_seen_wall_m = 0.85f;
  // Wall guard: translating with the sonars' free distance along its command (path_free) below
  // this, the explorer stops on its own before the safety layer's
  // protective stop (0.35 m) has to: aligned with the corridor axis (perceived and odometric
  // heading within sonar_guard_axis_deg) it is the corridor's end (stop_at_end, probe the
  // sides); otherwise it is a side wall the robot was steered at (recover: back off if there
  // is no room to turn, then scan). In a side advance or a back-off it ends that move as a
  // blocked path does. In the free worlds every protective stop had been one of these
  // (2026-12-14: 43 stops over 21 runs, all the footprint driven at a real wall). 0 = off.
  float sonar_guard_m = 0.5f;
  float sonar_guard_axis_deg = 12.0f;
  float scan_ahead_drop_bits = 0.3f;  // the guard's recovery scan keeps ahead within this of the best
  PathFreeFn path_free = nullptr;
  void* path_free_ctx = nullptr;
  float startup_timeout_s = 3.0f;
  int startup_valid_frames = 5;
  // Optional junction classifier.
  ClassifyFn classify = nullptr;
  void* classify_ctx = nullptr;
};

// Checks every field; Errc::invalid_argument with *why naming the field.
Status validate(const ExplorerConfig& c, const char** why);

struct Transition {
  int64_t t_us = 0;
  State from = State::startup;
  State to = State::startup;
  Reason reason = Reason::none;
};

struct ExplorerStats {
  uint32_t transitions = 0;
  uint32_t dropped_transitions = 0;  // ring overflow (the firmware drains too rarely)
  uint32_t ends = 0;
  uint32_t turns = 0;                // 90 deg turns taken at ends
  uint32_t dead_ends = 0;
  uint32_t recoveries = 0;
  uint32_t scans = 0;
  uint32_t side_probes = 0;          // probes in the middle of corridors
  uint32_t cue_probes = 0;           // ... of them scheduled by the opening cue
  uint32_t side_turns = 0;           // side corridors taken from the middle of a corridor
  uint32_t memory_hits = 0;          // probe points answered from memory
  uint32_t heading_outliers = 0;     // follow frames steered on odometry instead
  uint32_t blocked = 0;              // ways ahead the safety layer reported blocked
  uint32_t false_ends = 0;           // short distances not taken as an end: the way ahead is open
  uint32_t probes_deferred = 0;      // side-probe points passed on: no room to turn in place
  uint32_t room_back_offs = 0;       // end stops that reversed for room to turn (make_room)
  uint32_t branch_revisits = 0;      // end stops at a place the branch memory knew
  uint32_t branch_reordered = 0;     // ... where it changed the probe order from the alternation
  uint32_t pulled_frames = 0;        // follow/approach frames steered on the pull anchor
  uint32_t pull_resyncs = 0;         // pulls that outlasted pull_hold_m (anchor restarted)
  uint32_t align_back_offs = 0;      // align turns that reversed first for room
  uint32_t wall_guards = 0;          // stops of the sonar wall guard (sonar_guard_m)
  uint32_t wall_guard_ends = 0;      // ... of them taken as the corridor's end
  uint32_t rotation_guards = 0;      // ... of them rotations in place the sonars saw closed
  uint32_t wall_brakes = 0;          // translations zeroed in other states (slew remainders)
  uint32_t forward_back_offs = 0;    // back-offs driven forward: the rear closed, the front open
  uint32_t state_entries[kStateCount] = {};
};

inline constexpr int kScanBins = 360;     // at 1 deg steps at most
inline constexpr int kSidePlaces = 256;   // remembered side-probe points
inline constexpr int kTransitionRing = 32;

class Explorer {
 public:
  Explorer() = default;
  Status init(const ExplorerConfig& cfg);
  void reset(int64_t t_us);

  // One control step; returns the clamped velocity command.
  Command step(const Input& in);

  [[nodiscard]] State state() const { return state_; }
  [[nodiscard]] Reason last_reason() const { return last_reason_; }
  [[nodiscard]] const ExplorerStats& stats() const { return stats_; }
  [[nodiscard]] const ExplorerConfig& config() const { return cfg_; }
  [[nodiscard]] Command last_command() const { return cmd_; }
  // Oldest unread transition; false when none.
  bool pop_transition(Transition& out);
  [[nodiscard]] int pending_transitions() const { return ring_count_; }
  // The last scan (for logs and tests): entropy per bin, clockwise from the scan start.
  [[nodiscard]] int scan_bins() const { return scan_n_; }
  [[nodiscard]] float scan_entropy(int i) const;
  // Dead-reckoned pose with the heading snapped to the corridor axes (metres, radians CCW).
  [[nodiscard]] double pose_x() const { return est_x_; }
  [[nodiscard]] double pose_y() const { return est_y_; }
  [[nodiscard]] double pose_theta() const { return theta_ + theta_off_; }
  [[nodiscard]] int side_places() const { return n_places_; }
  [[nodiscard]] const BranchMemory& branch_memory() const { return branches_; }
  // Entropy references used by the probe decision.
  [[nodiscard]] float corridor_entropy() const { return h_corridor_; }
  [[nodiscard]] float wall_entropy() const { return h_wall_; }
  [[nodiscard]] float probe_entropy(int side) const { return side == 0 ? h_first_ : h_second_; }

 private:
  struct Place {
    float x = 0.0f, y = 0.0f;
    uint8_t open = 0;          // bit per absolute direction (0..3, pi/2 steps CCW)
    uint8_t probed = 0;        // directions probed
    std::array<uint8_t, 4> taken{};
  };
  void enter(State s, Reason r, int64_t t_us);
  Command follow(const Input& in);
  [[nodiscard]] Command rotate(double remaining_ccw_rad, float max_dps) const;
  void start_turn(State s, double delta_ccw_rad, Reason r, int64_t t_us);
  void start_scan(Reason r, int64_t t_us);
  void finish_scan(const Input& in);
  void finish_probe_side(const Input& in);
  void choose_end_probe_order();
  [[nodiscard]] float side_threshold() const;
  [[nodiscard]] bool side_open(float h) const;
  [[nodiscard]] float elapsed_s(int64_t t_us) const;
  Command limit(Command c, float dt);
  void update_pose(const Input& in);
  [[nodiscard]] int dir_index(double theta) const;
  [[nodiscard]] float odo_heading_deg() const;
  [[nodiscard]] double axis_correction() const;  // CCW rad onto the snapped axis (probe_align_max_deg)
  int find_place(double x, double y, double radius, bool with_open) const;
  int choose_direction(const Place& pl, int fwd);
  bool side_probe_point(const Input& in);
  [[nodiscard]] bool room_for_side_probe(const Input& in);
  bool make_room(const Input& in, Command& c);
  // Pull rejection (ExplorerConfig::pull_*): the anchor of the implied corridor axis.
  void update_pull(const Input& in, double ds, bool settled);
  [[nodiscard]] float steer_heading_deg(const Percept& p) const;  // the anchor's when pulled
  bool pull_anchored_ = false;
  int pull_n_ = 0;             // frames in the anchor so far
  double pull_axis_ = 0.0;     // implied corridor axis (CCW rad, pose_theta()'s frame)
  bool pulled_ = false;        // this frame's perceived heading is pulled
  double pull_m_ = 0.0;        // travelled while pulled
  int64_t pull_t0_us_ = 0;     // when the current pull began
  [[nodiscard]] bool elapsed_pull_ok(int64_t t_us) const;  // the pull is younger than pull_hold_s
  bool align_back_ = false;    // follow: reversing for room before the align turn
  bool align_back_done_ = false;
  double align_x_ = 0.0, align_y_ = 0.0;
 public:
  // The pull anchor (for logs and tests): established, this frame pulled, its heading.
  [[nodiscard]] bool pull_anchored() const { return pull_anchored_; }
  [[nodiscard]] bool heading_pulled() const { return pulled_; }
  [[nodiscard]] float anchor_heading_deg() const;
 private:
  bool room_active_ = false;   // make_room: reversing for room to turn
  bool room_done_ = false;     // ... done at this stop
  double room_x_ = 0.0, room_y_ = 0.0;
  int64_t room_t0_us_ = 0;
  void finish_side_probe(const Input& in, float h);

  ExplorerConfig cfg_{};
  State state_ = State::startup;
  Reason last_reason_ = Reason::none;
  int64_t state_t0_us_ = 0;
  int64_t last_t_us_ = -1;
  Command cmd_{};
  ExplorerStats stats_{};

  // Lateral filter (see ExplorerConfig::lateral_*).
  float lat_m_ = 0.0f;         // offset from the centre line, > 0 right
  float width_m_ = 0.0f;       // corridor width
  int lat_n_ = 0;              // accepted measurements since the last restart
  int lat_reject_ = 0;         // consecutive gated-out measurements
  float lat_resync_sum_ = 0.0f, lat_resync_w_ = 0.0f;
  double lat_since_m_ = 0.0;   // travelled since the last accepted measurement
  int close_frames_ = 0;
  void update_lateral(const Input& in, double ds, float heading_deg);
  void reset_lateral();
 public:
  // The lateral filter (for logs and tests): established, offset and width.
  [[nodiscard]] bool lateral_known() const;
  [[nodiscard]] float keep_right_m() const;
  [[nodiscard]] float lateral_m() const { return lat_m_; }
  [[nodiscard]] float width_m() const { return width_m_; }
 private:
  // End check: (travel, distance) samples of this corridor.
  static constexpr int kEndRing = 64;
  std::array<float, kEndRing> end_s_{};
  std::array<float, kEndRing> end_d_{};
  int end_head_ = 0, end_n_ = 0;
  double follow_s_ = 0.0;      // travelled in follow since the corridor began
 public:
  // The odometric end check over the samples so far (ExplorerConfig::end_check_m).
  [[nodiscard]] bool end_consistent() const;
  [[nodiscard]] int end_samples() const { return end_n_; }
  [[nodiscard]] double follow_travel_m() const { return follow_s_; }
 private:
  // Follow.
  int end_frames_ = 0;
  int valid_frames_ = 0;
  int64_t last_valid_us_ = 0;
  int64_t stall_since_us_ = -1;
  bool from_stall_ = false;
  bool from_blocked_turn_ = false;  // recover entered on a turn/scan timeout: back off first
  bool blocked_stop_ = false;  // stop_at_end entered for a blocked path (keep h_wall_)
  // Blocked places (odometry frame) and the reaction to a blocked path.
  struct BlockedPlace { double x = 0.0, y = 0.0; int64_t t_us = -1; };
  static constexpr int kBlockedPlaces = 8;
  std::array<BlockedPlace, kBlockedPlaces> blocked_at_{};
  int blocked_next_ = 0;
  int64_t blocked_react_us_ = -1;  // last reaction
  uint8_t blocked_back_ = 0;       // back_off for a blocked path: 1 forward was blocked, 2 a rotation,
                                   // 3 a probe's rotation the wall guard stopped (then probe again),
                                   // 4 another rotation it stopped (then scan); 3 and 4 back_off_m
  bool on_path_blocked(const Input& in, int64_t t);
  enum class Guard : uint8_t { none, stop, brake };  // brake: translation zeroed, state kept
  Guard on_wall_guard(const Input& in, const Command& cmd, int64_t t);
  void side_advance_blocked(const Input& in, Reason why, int64_t t);
  void back_off_blocked(Reason why, int64_t t);
  [[nodiscard]] int blocked_place_ahead(const Input& in, int64_t t) const;  // index or -1
  [[nodiscard]] bool stopped_at_seen_wall(const Input& in) const;
  float h_corridor_ = 0.0f;    // max entropy seen facing down the current corridor
  float h_wall_ = 0.0f;        // entropy facing the end wall at the stop
  bool has_corridor_h_ = false;
  bool corridor_fresh_ = true;
  // Entropy of the last follow frames facing along the corridor (open_ahead_*).
  static constexpr int kAheadRing = 32;
  std::array<float, kAheadRing> ahead_h_{};
  int ahead_head_ = 0, ahead_n_ = 0;
  float h_ahead_ref_ = 0.0f;   // max entropy ahead in this corridor, open view (open_ahead_ref_m)
  bool has_ahead_ref_ = false;
  float h_open_max_ = 0.0f;    // the highest corridor entropy of the run (not_wall_ahead)
  [[nodiscard]] bool not_wall_ahead() const;
  double end_skip_m_ = 0.0;    // no end decision before follow_s_ reaches this
  void push_ahead(float h);
 public:
  // The way ahead is open by the entropy (ExplorerConfig::open_ahead_drop_bits).
  [[nodiscard]] bool ahead_open() const;
 private:

  // Turns: odometric rotation accumulated from successive theta differences (CCW).
  double theta_ = 0.0;
  bool have_theta_ = false;
  double turned_ = 0.0;
  double turn_goal_ = 0.0;
  double back_x_ = 0.0, back_y_ = 0.0;
  bool back_dir_chosen_ = false;
  float back_dir_ = -1.0f;         // back_off: -1 reverse; +1 forward (the rear closed, the front open)
  double approach_m_ = 0.0;    // odometric distance to creep in approach
  bool sampling_ = false;      // probe: at the angle, sampling entropy
  int64_t sample_t0_us_ = 0;
  float sample_sum_ = 0.0f;
  int sample_n_ = 0;
  float h_first_ = 0.0f;
  float h_second_ = 0.0f;
  BranchMemory branches_{};    // ends and the exits taken from them (branch_memory)
  int branch_place_ = -1;      // ... the entry of the current end stop
  bool left_first_ = true;     // side probed first at this end
  bool next_left_first_ = true;

  // Dead reckoning and the side-probe memory.
  double est_x_ = 0.0, est_y_ = 0.0, theta_off_ = 0.0;
  bool have_axis_ = false;     // the snapped frame has been aligned by the perception
  int agree_frames_ = 0;
  int disagree_frames_ = 0;
  double odo_x_ = 0.0, odo_y_ = 0.0;
  double travelled_ = 0.0;     // along the corridor since the last probe point or turn
  double path_m_ = 0.0;        // total path length in follow (the opening cue's odometer)
  double cue_at_m_ = -1.0;     // a cue probe is due when path_m_ reaches this (< 0: none)
  double probe_gap_m_ = 0.0;   // travelled between the previous probe point and this one
  bool cue_probe_ = false;     // the current side probe was scheduled by the opening cue
  bool probe_deferred_ = false;  // the current probe point waits for room to turn
  bool mid_probe_ = false;     // the probe states serve a side probe (not an end)
  float h_axis_ = 0.0f;        // entropy facing along the corridor at the probe point
  int place_ = -1;             // memory entry of the current probe point
  double advance_sign_ = 0.0;  // side being approached in side_advance (+1 left, -1 right)
  int advance_phase_ = 0;      // side_advance phase (see step())
  double axis_goal_ = 0.0;     // side_advance: the corridor axis as a turned_ value
  double s_along_ = 0.0;       // side_advance: distance along the axis from the first open point
  double last_open_s_ = 0.0;
  double centre_s_ = 0.0;
  bool centre_known_ = false;
  int edge_steps_ = 0;
  uint8_t this_open_ = 0;      // open directions found at this probe point
  uint8_t prev_open_ = 0;      // ... and at the previous one on this pass
  std::array<Place, kSidePlaces> places_{};
  int n_places_ = 0;
  uint32_t rng_ = 0x9e3779b9u;

  // Scan.
  int scan_n_ = 0;
  std::array<float, kScanBins> scan_sum_{};
  std::array<uint16_t, kScanBins> scan_cnt_{};
  std::array<float, kScanBins> scan_mean_{};
  bool scan_for_junction_ = false;
  bool scan_ahead_ = false;        // the recovery scan after a wall guard: prefer the way ahead

  // Transition ring.
  std::array<Transition, kTransitionRing> ring_{};
  int ring_head_ = 0;
  int ring_count_ = 0;
};

// Angle helpers (radians).
double wrap_pi(double a);

}  // namespace lrnav::explore
