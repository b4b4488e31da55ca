// SPDX-License-Identifier: MIT
// Kalman filter of chapter 5 and appendix B on the state X = (theta, theta_dot, d, d_dot):
//   theta  heading in degrees, positive = turned right of the corridor axis
//   d      distance to the end of the corridor in metres
// Constant-velocity model (eqs. 5.4-5.6): X' = Phi X + U, Phi = [1 T 0 0; 0 1 0 0; 0 0 1 T; 0 0 0 1],
// Q = diag(sw_theta^2 T, su_theta^2 T, sw_d^2 T, su_d^2 T) (eq. 5.12 with sw = 0, scaled by T so it
// does not depend on the frame rate).
// Observations (eqs. 5.8-5.11): measurement i's raw value v_i is mapped by its calibrated
// linear model (core/linear_model.h, value -> state) to y_i = gain_i v_i + offset_i, which
// observes theta (rows 1-5) or d (rows 6-8) with residual variance R_i. This is the observation
// matrix of eq. 5.9 (entries 1/gain_i on the raw scale) written in state units;
// observation_matrix() returns it on the raw scale for inspection.
// Measurements are taken one at a time (R is diagonal, so this equals the batch update of
// eqs. B.14-B.16 and needs no 8x8 inverse); the covariance uses the Joseph form.
//
// Robustness: invalid, non-finite or zero-weight measurements are dropped; every division is
// guarded; a non-finite state or covariance resets the filter to its initial values; the
// covariance is kept symmetric with its diagonal in [min_variance, max_variance] and its
// correlations below 1. No heap, no exceptions: fixed-size Eigen matrices only.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "core/linear_model.h"
#include "core/measure_id.h"
#include "core/status.h"

namespace lrnav {

// One raw measurement of a frame, in the measure's own units (sub-pixel column in 32-pixel
// image coordinates for heading measures; tau in s, Jeffrey divergence or entropy
// difference in bits for the distance measures). weight in (0, 1] scales the confidence:
// the variance used is model.variance / weight.
struct Observation {
  float value = 0.0f;
  float weight = 1.0f;
  bool valid = false;
};
using Observations = std::array<Observation, kMeasures>;  // indexed by MeasureId

struct KalmanParams {
  // Raw value -> state models, one per MeasureId (from the calibration file).
  std::array<LinearModel, kMeasures> model{};
  // Relative noise per measure: R_i = variance_i + (rel_sd_i * max(|prediction|, |y_i|))^2. The
  // distance measures' errors grow with the distance (time-to-collision is 1/C with C ~ 1/d),
  // which a constant variance cannot express; 0 keeps R_i = variance_i (the dissertation's).
  std::array<float, kMeasures> rel_sd{};
  float sigma_u_theta = 0.03f;  // random heading acceleration, deg/s per sqrt(s)  (Table 5.1: 0.03)
  float sigma_u_d = 0.05f;      // random speed change, m/s per sqrt(s)  (see docs/algorithms/filter.md)
  // Random walk of theta and d themselves (deg and m per sqrt(s)); eq. 5.12 has none (0).
  // With the speed known (observe_speed) the distance would otherwise stop listening to its
  // measurements once its variance has shrunk.
  float sigma_w_theta = 0.0f;
  float sigma_w_d = 0.0f;
  // Initial state (eq. 5.13): straight ahead, 15 m to go, driving at 0.4 m/s.
  float theta0_deg = 0.0f;
  float theta_dot0 = 0.0f;
  float d0_m = 15.0f;
  float d_dot0 = -0.4f;
  // Initial standard deviations of the four state components.
  float sd_theta0 = 10.0f;   // deg
  float sd_theta_dot0 = 2.0f;  // deg/s
  float sd_d0 = 10.0f;       // m
  float sd_d_dot0 = 0.1f;    // m/s
  // A measurement whose innovation exceeds gate_sigma * sqrt(S) is rejected as an outlier;
  // 0 disables the gate. After max_rejections consecutive rejections of one measure the
  // next one is accepted anyway, so that a wrong state cannot lock out every measurement.
  float gate_sigma = 0.0f;
  uint8_t max_rejections = 8;
  // Huber weighting (robust, never locks out): a measurement whose normalised innovation
  // nu = |y - x| / sqrt(S) exceeds huber_k has its variance inflated by nu / huber_k, so its
  // pull on the state is bounded by huber_k sigmas. 0 disables it.
  float huber_k = 0.0f;
  // Standard deviation of the odometry speed that observe_speed() feeds to d_dot, m/s.
  float speed_sd = 0.02f;
  // Covariance clamp (state units squared) and the largest time step a predict() accepts.
  float min_variance = 1e-6f;
  float max_variance = 1e6f;
  float max_dt_s = 5.0f;
  // A measurement mapped to more than this in magnitude (deg or m) is nonsense and dropped.
  float max_abs_measurement = 1e4f;
};

// The documented defaults: Table 5.1's residual variances (heading rows in deg^2 as the
// table gives them; z1 = 0.24 m^2; z2, z3 = 8350, i.e. practically unused until calibrated),
// identity gains (the table's 1/k_i, 1/l_i belong to the author's camera and raw scales and
// are replaced by the calibration file), sigma_u_theta = 0.03 and eq. 5.13's initial state.
KalmanParams table_5_1_params();

// Checks a parameter set: every number finite, variances and gains non-zero, limits ordered.
// Returns invalid_argument naming nothing (the caller knows which file it read); use
// kalman_params_problem() for a message.
Status validate(const KalmanParams& p);
// A short text naming the first problem of p, or nullptr when p is valid.
const char* kalman_params_problem(const KalmanParams& p);

class KalmanFilter {
 public:
  using Vec4 = Eigen::Matrix<float, 4, 1>;
  using Mat4 = Eigen::Matrix<float, 4, 4>;
  using ObsMatrix = Eigen::Matrix<float, kMeasures, 4>;
  enum Index : int { kTheta = 0, kThetaDot = 1, kDist = 2, kDistDot = 3 };

  KalmanFilter();                                  // table_5_1_params()
  explicit KalmanFilter(const KalmanParams& p);    // invalid p: falls back to table_5_1_params()

  // Replaces the parameters (and resets) when p is valid; leaves the filter as it was otherwise.
  Status configure(const KalmanParams& p);
  const KalmanParams& params() const { return p_; }

  // Back to the initial state and covariance.
  void reset();
  // New corridor: distance back to d0 (its variance to sd_d0^2), heading kept.
  void reset_distance();
  void reset_distance(float d0_m, float d_dot);
  // Back in the same corridor after turning on the spot (a side probe): heading and its
  // rate back to the initial values, the distance and its rate kept.
  void reset_heading();

  // Time update over dt seconds (eqs. 5.6, B.17). A negative or non-finite dt is ignored,
  // dt above max_dt_s is clamped.
  void predict(float dt_s);
  // Measurement update (eqs. B.14-B.16). Returns how many measurements were used.
  int update(const Observations& z);
  // One frame: predict over dt, then update unless the frame was gated (skipped by the
  // rapid-perception gate), in which case only the prediction is made.
  int step(float dt_s, const Observations& z, bool gated);
  // The robot's own forward speed (odometry or command), a direct measurement of
  // d_dot = -speed with standard deviation speed_sd; the distance measures then only have
  // to fix the offset of d. Ignored when not finite or negative.
  bool observe_speed(float speed_mps);
  // A gated frame's filter step: predict(dt_s) then observe_speed(speed_mps) with one
  // condition() after both instead of one after each (the prediction's clamps and
  // symmetrisation are applied together with the update's; P stays symmetric through the
  // prediction, so the result differs only when a clamp is hit: docs/performance.md).
  bool predict_observe_speed(float dt_s, float speed_mps);
  // The end wall's expansion between two frames baseline_m of travel apart
  // (core/end_wall_ttc.h, EndWallReading): e = baseline_m / d, a measurement that is linear
  // in the image noise but not in d, so the update is an iterated extended Kalman step
  // (the observation linearised about the posterior, a few Gauss-Newton iterations) rather
  // than a linear update with b / e: inverting a reading that scatters about a small value
  // gives a distance whose noise is skewed and, once the contractions are dropped, biased
  // near. Variance: sd_e^2 * inflate (inflate >= 1: correlated readings) through the
  // linearisation, plus (rel_sd * max(prior, linearisation point))^2 in metres^2, rel_sd
  // the model error of dist_ttc (KalmanParams::rel_sd) as in update(); Huber-weighted like
  // every distance update. Returns whether the update was made.
  bool update_expansion(float expansion, float baseline_m, float sd_expansion, float inflate = 1.0f);

  const Vec4& state() const { return x_; }
  const Mat4& covariance() const { return P_; }
  float heading_deg() const { return x_(kTheta); }
  float distance_m() const { return x_(kDist); }
  float heading_sd_deg() const;
  float distance_sd_m() const;

  // Eq. 5.9's M on the raw measurement scale: row i has 1/gain_i in the column it observes.
  ObsMatrix observation_matrix() const;

  // How often a non-finite value forced a reset; how many updates were rejected by the gate.
  uint32_t nonfinite_resets() const { return nonfinite_resets_; }
  uint32_t gate_rejections() const { return gate_rejections_; }

 private:
  bool scalar_update(int k, float y, float r, bool robust);
  void condition();  // symmetrise, clamp; reset when non-finite
  bool predict_unconditioned(float dt_s);  // predict() without its condition(); false: dt ignored

  KalmanParams p_{};
  Vec4 x_ = Vec4::Zero();
  Mat4 P_ = Mat4::Identity();
  std::array<uint8_t, kMeasures> rejected_run_{};
  uint32_t nonfinite_resets_ = 0;
  uint32_t gate_rejections_ = 0;
};

}  // namespace lrnav
