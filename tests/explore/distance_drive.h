// SPDX-License-Identifier: MIT
// Open-loop evaluation of the distance to the end of the corridor at the controller's frame
// rate (issue 4, blocker "false ends"): the simulated camera is driven straight down every
// corridor of a world, along its centre line in both directions, at the explorer's speed and
// frame rate (30 Hz, 0.4 m/s, slowing down near the end as the explorer does), and the
// production perception (core/perception.h, default calibration) is fed the frames and the
// odometric speed. The true distance from the camera to the wall ahead is computed for the
// score only; perception never sees it.
//
// A drive ends where the explorer would stop: the filtered distance at or below the stop
// distance for end_confirm_frames consecutive frames. A "false end" is such a stop with the
// true end further than false_end_m. With side_probe_m > 0 the drive also mimics the
// explorer's side probes: every side_probe_m of travel (while the estimate, if valid, is at
// least probe_min_end_m) the camera stops and perception is reset as the controller does when
// the explorer re-enters follow after a probe (reset_heading(), or a full reset).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/perception.h"
#include "drivers/sim/world.h"

namespace lrnav::test {

struct DriveOptions {
  double rate_hz = 30.0;          // camera frame rate
  double speed_mps = 0.40;        // explorer max_speed_mps
  double accel_mps2 = 0.5;        // explorer accel_mps2
  double stop_distance_m = 1.5;   // explorer stop_distance_m
  double slow_zone_m = 1.5;       // explorer slow_zone_m
  double min_speed_frac = 0.25;   // explorer min_speed_frac
  int end_confirm_frames = 3;     // explorer end_confirm_frames
  double side_probe_m = 0.0;      // 0: no probes; 1.0: the explorer's side_probe_interval_m
  double probe_min_end_m = 3.0;   // explorer side_probe_min_end_m
  // true: a probe resets perception entirely (the controller before it kept the distance
  // across side probes); false: Perception::reset_heading(), as the controller does now.
  bool probe_full_reset = false;
  double false_end_m = 3.0;       // a stop with the true end further than this is false
  double yaw_wobble_deg = 2.0;    // sinusoidal heading error while driving
  double yaw_period_s = 7.0;
  double odom_scale = 1.01;       // odometric speed / true speed
  double min_start_ahead_m = 3.0; // drives with less corridor ahead are skipped
  uint64_t seed = 1;
  PerceptionConfig perception{};
  double ttc_rel_sd = -1.0;       // >= 0: replaces the calibration's dist_ttc rel_sd
};

// Error statistics in one bin of true distance.
struct DistanceBin {
  double lo = 0.0, hi = 0.0;
  int frames = 0;            // frames with a valid estimate in the bin
  int invalid = 0;           // frames in the bin without a valid estimate
  double bias_m = 0.0;       // median of estimate - truth
  double median_abs_rel = 0.0;  // median of |estimate - truth| / truth
  double p10_ratio = 0.0;    // 10th percentile of estimate / truth
  double below_2m = 0.0;     // fraction of valid frames reading < 2 m
};

struct DriveResult {
  std::string world;
  int drives = 0;
  int real_ends = 0;         // drives that stopped with the true end within false_end_m
  int false_ends = 0;        // drives that stopped with the true end further away
  int no_end = 0;            // drives that reached the wall without a stop
  std::vector<double> false_end_truth_m;  // true distance at each false end
  std::array<DistanceBin, 5> bins{};      // 0-2, 2-4, 4-6, 6-10, 10-30 m
  int frames = 0;
  std::string error;
};

// Drives every corridor of the world in both directions.
DriveResult drive_world(const sim::World& world, const DriveOptions& opt);

// Adds b's raw samples to a (for totals over several worlds): the bins are recomputed.
struct DriveSamples {
  std::vector<float> est, truth;
  std::vector<uint8_t> valid;
  std::vector<float> ttc;  // this frame's end-wall TTC reading in metres, -1 when invalid
  std::vector<float> e, e_sd, e_b;  // the expansion reading (e_b = 0: none)
  std::vector<int> drive;
};
DriveResult drive_world(const sim::World& world, const DriveOptions& opt, DriveSamples* samples);
std::array<DistanceBin, 5> bin_samples(const DriveSamples& s);

}  // namespace lrnav::test
