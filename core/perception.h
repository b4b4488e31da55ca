// SPDX-License-Identifier: MIT
// The per-frame perception pipeline (chapters 3-5, section 8.4):
//   frame -> rapid-perception gate -> 5 heading measures + 3 distance measures
//         -> robust heading fusion (outlier rejection) -> Kalman filter (theta, theta', d, d').
// A gated frame (entropy nearly unchanged since the last fully processed frame) skips the
// measures and only advances the filter's prediction. process() touches no heap.
#pragma once

#include <array>
#include <cstdint>

#include "core/calibration.h"
#include "core/end_wall_ttc.h"
#include "core/column_estimate.h"
#include "core/frame.h"
#include "core/frame_entropy.h"
#include "core/gate.h"
#include "core/kalman_filter.h"
#include "core/measure_id.h"
#include "core/measure_lights.h"
#include "core/status.h"

namespace lrnav {

struct PerceptionConfig {
  float hfov_deg = 56.0f;      // horizontal field of view; overrides the calibration's
  bool gate_enabled = true;    // rapid perception (section 8.4)
  float gate_fraction = 0.01f; // gate threshold, fraction of the corridor's first-frame entropy
  // Process at least every (max_skips + 1)-th frame; 0: no limit (the dissertation's gate).
  // 1 bounds the filter's coasting to one frame: on the drive sets the filtered heading MAE
  // is 1.36 deg with 1 and 1.52 deg without a limit (docs/accuracy.md).
  uint16_t gate_max_skips = 1;
  float horizon_row = -1.0f;   // horizon row in frame pixels; < 0: (H - 1) / 2 (level camera)
  LightsParams lights{};
  // Near the end wall the corridor's converging lines leave the frame and the heading
  // measures read the end wall's own edges: within near_end_m of the end (by the filter's
  // predicted distance) their filter weight falls as (d / near_end_m)^4. 0 disables it.
  float near_end_m = 3.5f;
  // End-wall time-to-collision by travelled distance (docs/algorithms/distance.md, "Frame
  // rate"): baselines of a fixed travel (integrated from the speed given to process()) and
  // the filter observing the expansion itself (KalmanFilter::update_expansion). false: the
  // earlier scheme, baselines by time and speed * tau as a linear measurement of d.
  bool ttc_by_travel = true;
  EndWallParams end_wall{};  // its hfov_deg is replaced by hfov_deg above
  // Consecutive readings share frames, so their errors are correlated: the expansion's
  // variance can be multiplied by max(1, ttc_correlation * baseline / travel since the
  // previous update); 0 (the default: inflating made the filter lag behind the real end in
  // the open-loop drives, tests/explore/distance_drive) leaves it alone.
  float ttc_correlation = 0.0f;
  // distance_valid needs the filter's standard deviation of the distance to be at most
  // distance_valid_sd_m + distance_valid_rel * distance (a filter still near its far initial
  // value, or coasting on weak evidence, gives no distance the explorer may end on).
  float distance_valid_sd_m = 0.3f;
  float distance_valid_rel = 0.25f;
  // No end-wall reading below this speed: turning on the spot changes the view without
  // travel, which the travel baselines would read as a change of distance.
  float ttc_min_speed_mps = 0.05f;
};

struct PerceptionOutput {
  bool valid = false;          // the frame was informative and the filter state is usable
  bool gated = false;          // the gate skipped the measures on this frame
  float heading_deg = 0.0f;    // filtered heading, positive = turned right of the corridor axis
  float heading_raw_deg = 0.0f;// fused heading of this frame before the filter
  bool heading_valid = false;  // heading_deg is backed by at least one measurement
  bool heading_raw_valid = false;
  float heading_sigma_deg = 0.0f;  // filter's standard deviation of heading_deg
  float distance_m = 0.0f;     // filtered distance to the end of the corridor
  bool distance_valid = false;
  float entropy = 0.0f;        // whole-frame entropy (bits), the gate's quantity
  std::array<ColumnEstimate, kHeadingMeasures> col{};  // per heading measure, 32-px columns
  std::array<float, kHeadingMeasures> col_heading_deg{};  // calibrated heading per measure
  std::array<bool, kHeadingMeasures> col_used{};          // survived outlier rejection
  std::array<float, kDistanceMeasures> dist_m{};          // per distance measure, metres
  std::array<float, kDistanceMeasures> dist_raw{};        // raw values (speed*tau m, bits, bits)
  std::array<bool, kDistanceMeasures> dist_valid{};
  // The end-wall reading the filter took (ttc_by_travel): expansion, its standard error and
  // the travel baseline; expansion_valid false when there was none.
  bool expansion_valid = false;
  float expansion = 0.0f;
  float expansion_sd = 0.0f;
  float expansion_baseline_m = 0.0f;
};

// Robust fusion of the calibrated per-measure headings: weighted median (weights
// confidence / variance), then the weighted mean of the measures within the outlier gate.
// Marks used[i]; returns false when no measure is valid.
bool fuse_headings(const std::array<float, kHeadingMeasures>& heading_deg,
                   const std::array<bool, kHeadingMeasures>& valid,
                   const std::array<float, kHeadingMeasures>& weight,
                   const std::array<float, kHeadingMeasures>& sigma_deg, float outlier_sigma,
                   float outlier_floor_deg, float& fused, std::array<bool, kHeadingMeasures>& used);

template <int W, int H>
class Perception {
 public:
  Perception() = default;
  // Validates the configuration and calibration (finite, positive variances, hfov in
  // (10, 170) degrees) and resets the state.
  Status init(const PerceptionConfig& cfg, const Calibration& cal);
  // One frame at time t_us (monotonic microseconds) while the robot moves at speed_mps.
  const PerceptionOutput& process(const Frame<W, H>& frame, int64_t t_us, float speed_mps);
  // New corridor or after a turn: resets the gate's reference and the filter.
  void reset();
  // Back on the same corridor's axis after turning on the spot (a side probe): like reset()
  // but the filter's distance to the end is kept (the robot has not moved), so the explorer
  // does not start every metre from the filter's far initial value.
  void reset_heading();
  const PerceptionOutput& output() const { return out_; }
  const Calibration& calibration() const { return cal_; }

 private:
  PerceptionConfig cfg_{};
  Calibration cal_{};
  PerceptionOutput out_{};
  bool initialised_ = false;
  // Gate, filter and distance-measure state.
  Gate gate_{};
  int64_t last_t_us_ = 0;                // time of the last frame the filter saw
  bool has_last_t_ = false;
  FrameHistogram prev_hist_{};           // of the last fully processed frame (distance measures)
  float prev_entropy_ = 0.0f;
  // The gate's statistic (the entropy of every kGateRowStep-th row) and the frame's entropy
  // at the gate's reference frame, the last one it let through: a gated frame's entropy is
  // estimated from them (process()).
  float gate_ref_stat_ = 0.0f;
  float gate_ref_entropy_ = 0.0f;
  int64_t prev_frame_t_us_ = 0;
  bool has_prev_frame_ = false;
  float travel_m_ = 0.0f;                // odometric travel since reset (speed * dt)
  float last_update_travel_m_ = 0.0f;    // travel at the last end-wall update
  bool has_ttc_update_ = false;
  KalmanFilter kf_{};
  EndWallTtc<W, H> end_wall_{};          // frame history for the end-wall time-to-collision
  EndWallParams end_wall_params_{};
};

}  // namespace lrnav
