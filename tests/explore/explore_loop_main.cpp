// SPDX-License-Identifier: MIT
// Tuning tool (not a test): explore_loop [WORLD.toml|builtin] [minutes] [seed] [-v] [-lat] [-real]
//   [-trace FILE] [explorer_field=value ...] [ttc_by_travel=0|1 (perception, with -real)]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "drivers/sim/world_toml.h"
#include "tests/explore/sim_loop.h"

namespace {
// key=value overrides of explorer fields, for tuning without rebuilding the library.
bool set_field(lrnav::explore::ExplorerConfig& c, const char* kv) {
  const char* eq = std::strchr(kv, '=');
  if (eq == nullptr) return false;
  const std::string k(kv, static_cast<size_t>(eq - kv));
  const double v = std::atof(eq + 1);
  const float f = static_cast<float>(v);
  const int i = static_cast<int>(v);
#define F(name) if (k == #name) { c.name = f; return true; }
#define I(name) if (k == #name) { c.name = i; return true; }
  F(max_speed_mps) F(heading_gain) F(lateral_gain) F(max_lateral_heading_deg) F(stop_distance_m)
  F(turn_distance_m) F(too_close_m) F(side_clearance_m) F(lateral_min_width_m) F(lateral_max_width_m)
  F(lateral_max_heading_deg) F(lateral_gate_m) F(lateral_meas_gain) F(lateral_hold_m) F(heading_agree_deg)
  F(heading_snap_gain) F(heading_trust_s) F(follow_settle_s) F(side_probe_interval_m) F(side_advance_m)
  F(side_edge_step_m) F(side_open_drop_bits) F(open_fraction) F(open_min_gain_bits) F(slow_zone_m)
  F(min_speed_frac) F(align_heading_deg) F(back_off_m) F(side_probe_min_end_m) F(side_probe_first_m)
  F(invalid_recover_s) F(approach_speed_mps) F(side_cue_ahead_m) F(probe_align_max_deg) I(side_cue_frames) F(end_check_m) F(end_wall_tol_m)
  F(open_ahead_drop_bits) F(false_end_skip_m) F(open_ahead_ref_m) F(side_memory_radius_m)
  F(blocked_back_off_m) F(blocked_memory_s) F(blocked_radius_m) F(blocked_retry_s) F(blocked_seen_wall_m)
  I(lateral_confirm) I(lateral_resync_frames) I(close_confirm_frames) I(heading_resync_frames)
  I(end_confirm_frames) I(open_ahead_frames)
#undef F
#undef I
  if (k == "scan_snap_to_axes") { c.scan_snap_to_axes = i != 0; return true; }
  if (k == "fuse_odometry") { c.fuse_odometry = i != 0; return true; }
  if (k == "straight_keeps_frame") { c.straight_keeps_frame = i != 0; return true; }
  return false;
}

// safety.key=value overrides of the protective layer (times in microseconds).
bool set_safety(lrnav::SafetyConfig& c, const char* kv) {
  if (std::strncmp(kv, "safety.", 7) != 0) return false;
  kv += 7;
  const char* eq = std::strchr(kv, '=');
  if (eq == nullptr) return false;
  const std::string k(kv, static_cast<size_t>(eq - kv));
  const double v = std::atof(eq + 1);
  const float f = static_cast<float>(v);
  const auto i = static_cast<int64_t>(v);
#define F(name) if (k == #name) { c.name = f; return true; }
#define I(name) if (k == #name) { c.name = i; return true; }
  F(stop_distance_m) F(slow_distance_m) F(turn_margin_m) F(lookahead_m) F(carve_tolerance_m)
  I(sonar_memory_us) I(clear_hold_us) I(blocked_after_us)
#undef F
#undef I
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  lrnav::sim::World w = lrnav::sim::default_world();
  lrnav::test::LoopOptions o;
  int pos = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-v") == 0) { o.verbose = true; continue; }
    if (std::strcmp(argv[i], "-lat") == 0) { o.lateral = true; continue; }
    if (std::strcmp(argv[i], "-real") == 0) { o.truth_perception = false; continue; }
    if (std::strcmp(argv[i], "-trace") == 0 && i + 1 < argc) { o.trace_csv = argv[++i]; continue; }
    if (std::strncmp(argv[i], "ttc_by_travel=", 14) == 0) {
      o.perception.ttc_by_travel = std::atoi(argv[i] + 14) != 0;
      continue;
    }
    if (std::strncmp(argv[i], "safety.", 7) == 0) {
      if (!set_safety(o.controller.safety, argv[i])) { std::fprintf(stderr, "unknown field: %s\n", argv[i]); return 2; }
      continue;
    }
    if (std::strchr(argv[i], '=') != nullptr) {
      if (!set_field(o.controller.explorer, argv[i])) { std::fprintf(stderr, "unknown field: %s\n", argv[i]); return 2; }
      continue;
    }
    if (pos == 0 && std::strcmp(argv[i], "builtin") != 0) {
      std::string err;
      if (!lrnav::sim::load_world_file(argv[i], w, err)) { std::fprintf(stderr, "%s\n", err.c_str()); return 2; }
    }
    if (pos == 1) o.minutes = std::atof(argv[i]);
    if (pos == 2) o.seed = std::strtoull(argv[i], nullptr, 10);
    ++pos;
  }
  const auto r = lrnav::test::run_loop(w, o);
  if (!r.error.empty()) { std::fprintf(stderr, "%s\n", r.error.c_str()); return 2; }
  std::printf("%s: %.1f min coverage=%.3f min_clear=%.3f dist=%.1f coll=%u corridors=%d/%d ends=%u turns=%u dead=%u rec=%u scans=%u gated=%u stops=%u blocked=%u\n",
              w.name.c_str(), r.sim_s / 60.0, r.coverage, r.min_clearance_m, r.distance_m, r.collisions,
              r.corridors_visited, r.corridors, r.ends, r.turns, r.dead_ends, r.recoveries, r.scans, r.gated_ticks, r.protective_stops, r.blocked);
  std::printf("%s", r.events.c_str());
  return 0;
}
