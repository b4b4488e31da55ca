// SPDX-License-Identifier: MIT
// Kalman filter of chapter 5 / appendix B. See kalman_filter.h and docs/algorithms/filter.md.
#include "core/kalman_filter.h"

#include <cmath>

namespace lrnav {
namespace {

constexpr float kTinyGain = 1e-12f;  // |gain| below this cannot map a value to the state

bool finite(float v) { return std::isfinite(v); }

int state_index_of(size_t measure) {
  return measure < static_cast<size_t>(kHeadingMeasures) ? KalmanFilter::kTheta : KalmanFilter::kDist;
}

}  // namespace

KalmanParams table_5_1_params() {
  KalmanParams p;
  // Table 5.1's residual variances, mapped from its row order (c1 lights, c2 entropy,
  // c3 symmetry, c4 vanishing point, c5 phase, z1 TTC, z2 Jeffrey, z3 entropy) to MeasureId.
  p.model[index_of(MeasureId::col_lights)].variance = 15.0f;
  p.model[index_of(MeasureId::col_entropy)].variance = 31.0f;
  p.model[index_of(MeasureId::col_symmetry)].variance = 31.0f;
  p.model[index_of(MeasureId::col_vp)].variance = 30.0f;
  p.model[index_of(MeasureId::col_phase)].variance = 57.0f;
  p.model[index_of(MeasureId::dist_ttc)].variance = 0.24f;
  p.model[index_of(MeasureId::dist_jeffrey)].variance = 8350.0f;
  p.model[index_of(MeasureId::dist_entropy)].variance = 8350.0f;
  return p;
}

const char* kalman_params_problem(const KalmanParams& p) {
  for (const LinearModel& m : p.model) {
    if (!finite(m.gain) || !finite(m.offset) || !finite(m.variance)) return "a measure model has a non-finite coefficient";
    if (std::fabs(m.gain) < kTinyGain) return "a measure model has a zero gain";
    if (!(m.variance > 0.0f)) return "a measure model has a variance that is not positive";
  }
  for (float v : p.rel_sd) {
    if (!finite(v) || v < 0.0f) return "a relative noise (rel_sd) is negative or not finite";
  }
  const float values[] = {p.sigma_u_theta, p.sigma_u_d, p.sigma_w_theta, p.sigma_w_d, p.theta0_deg, p.theta_dot0, p.d0_m, p.d_dot0,
                          p.sd_theta0, p.sd_theta_dot0, p.sd_d0, p.sd_d_dot0, p.gate_sigma,
                          p.huber_k, p.speed_sd, p.max_abs_measurement, p.min_variance, p.max_variance, p.max_dt_s};
  for (float v : values) {
    if (!finite(v)) return "a filter parameter is not finite";
  }
  if (p.sigma_u_theta < 0.0f || p.sigma_u_d < 0.0f || p.sigma_w_theta < 0.0f || p.sigma_w_d < 0.0f)
    return "process noise must not be negative";
  if (!(p.sd_theta0 > 0.0f) || !(p.sd_theta_dot0 > 0.0f) || !(p.sd_d0 > 0.0f) || !(p.sd_d_dot0 > 0.0f))
    return "initial standard deviations must be positive";
  if (p.gate_sigma < 0.0f) return "gate_sigma must not be negative";
  if (p.huber_k < 0.0f) return "huber_k must not be negative";
  if (!(p.speed_sd > 0.0f)) return "speed_sd must be positive";
  if (!(p.min_variance > 0.0f) || !(p.max_variance > p.min_variance))
    return "need 0 < min_variance < max_variance";
  if (!(p.max_dt_s > 0.0f)) return "max_dt_s must be positive";
  if (!(p.max_abs_measurement > 0.0f)) return "max_abs_measurement must be positive";
  return nullptr;
}

Status validate(const KalmanParams& p) {
  return kalman_params_problem(p) == nullptr ? Status{} : Status{Errc::invalid_argument};
}

KalmanFilter::KalmanFilter() : p_(table_5_1_params()) { reset(); }

KalmanFilter::KalmanFilter(const KalmanParams& p) : p_(validate(p).ok() ? p : table_5_1_params()) { reset(); }

Status KalmanFilter::configure(const KalmanParams& p) {
  const Status s = validate(p);
  if (!s.ok()) return s;
  p_ = p;
  reset();
  return s;
}

void KalmanFilter::reset() {
  x_ << p_.theta0_deg, p_.theta_dot0, p_.d0_m, p_.d_dot0;
  P_.setZero();
  P_(kTheta, kTheta) = p_.sd_theta0 * p_.sd_theta0;
  P_(kThetaDot, kThetaDot) = p_.sd_theta_dot0 * p_.sd_theta_dot0;
  P_(kDist, kDist) = p_.sd_d0 * p_.sd_d0;
  P_(kDistDot, kDistDot) = p_.sd_d_dot0 * p_.sd_d_dot0;
  rejected_run_.fill(0);
}

void KalmanFilter::reset_distance() { reset_distance(p_.d0_m, p_.d_dot0); }

void KalmanFilter::reset_distance(float d0_m, float d_dot) {
  x_(kDist) = finite(d0_m) ? d0_m : p_.d0_m;
  x_(kDistDot) = finite(d_dot) ? d_dot : p_.d_dot0;
  // Decorrelate the distance block from the heading block and restart its uncertainty.
  P_.row(kDist).setZero();
  P_.col(kDist).setZero();
  P_.row(kDistDot).setZero();
  P_.col(kDistDot).setZero();
  P_(kDist, kDist) = p_.sd_d0 * p_.sd_d0;
  P_(kDistDot, kDistDot) = p_.sd_d_dot0 * p_.sd_d_dot0;
  for (size_t i = kHeadingMeasures; i < static_cast<size_t>(kMeasures); ++i) rejected_run_[i] = 0;
}

void KalmanFilter::reset_heading() {
  x_(kTheta) = p_.theta0_deg;
  x_(kThetaDot) = p_.theta_dot0;
  P_.row(kTheta).setZero();
  P_.col(kTheta).setZero();
  P_.row(kThetaDot).setZero();
  P_.col(kThetaDot).setZero();
  P_(kTheta, kTheta) = p_.sd_theta0 * p_.sd_theta0;
  P_(kThetaDot, kThetaDot) = p_.sd_theta_dot0 * p_.sd_theta_dot0;
  for (size_t i = 0; i < static_cast<size_t>(kHeadingMeasures); ++i) rejected_run_[i] = 0;
}

void KalmanFilter::predict(float dt_s) {
  if (predict_unconditioned(dt_s)) condition();
}

bool KalmanFilter::predict_observe_speed(float dt_s, float speed_mps) {
  const bool predicted = predict_unconditioned(dt_s);
  if (!finite(speed_mps) || speed_mps < 0.0f) {
    if (predicted) condition();
    return false;
  }
  const float saved_gate = p_.gate_sigma;
  p_.gate_sigma = 0.0f;  // odometry is trusted, never gated
  const bool ok = scalar_update(kDistDot, -speed_mps, p_.speed_sd * p_.speed_sd, false);
  p_.gate_sigma = saved_gate;
  // A prediction that left a non-finite entry fails the update's variance test; the one
  // condition() still resets the filter then.
  if (ok || predicted) condition();
  return ok;
}

bool KalmanFilter::predict_unconditioned(float dt_s) {
  if (!finite(dt_s) || dt_s < 0.0f) return false;
  const float t = dt_s > p_.max_dt_s ? p_.max_dt_s : dt_s;
  // Phi X with Phi block diagonal [1 T; 0 1]: written out, it is exact and cheap.
  x_(kTheta) += t * x_(kThetaDot);
  x_(kDist) += t * x_(kDistDot);
  // Phi P Phi^T by rows then columns (Phi is the identity plus t in two places): the same
  // sums as the matrix products, without their multiplications by 0 and 1.
  P_.row(kTheta) += t * P_.row(kThetaDot);
  P_.row(kDist) += t * P_.row(kDistDot);
  P_.col(kTheta) += t * P_.col(kThetaDot);
  P_.col(kDist) += t * P_.col(kDistDot);
  P_(kTheta, kTheta) += p_.sigma_w_theta * p_.sigma_w_theta * t;
  P_(kDist, kDist) += p_.sigma_w_d * p_.sigma_w_d * t;
  P_(kThetaDot, kThetaDot) += p_.sigma_u_theta * p_.sigma_u_theta * t;
  P_(kDistDot, kDistDot) += p_.sigma_u_d * p_.sigma_u_d * t;
  return true;
}

bool KalmanFilter::scalar_update(int k, float y, float r, bool robust) {
  float s = P_(k, k) + r;  // innovation variance M S M^T + R for a unit row
  if (!finite(s) || !(s > 0.0f)) return false;
  const float innovation = y - x_(k);
  if (robust && p_.huber_k > 0.0f) {
    const float nu = std::fabs(innovation) / std::sqrt(s);
    if (nu > p_.huber_k) {
      r *= nu / p_.huber_k;
      s = P_(k, k) + r;
      if (!finite(s) || !(s > 0.0f)) return false;
    }
  }
  if (p_.gate_sigma > 0.0f && innovation * innovation > p_.gate_sigma * p_.gate_sigma * s) {
    ++gate_rejections_;
    return false;
  }
  const Vec4 gain = P_.col(k) / s;  // eq. B.14
  x_ += gain * innovation;          // eq. B.15
  // Joseph form of eq. B.16: (I - K m) P (I - K m)^T + K R K^T, m = e_k^T, written with the
  // rank-one updates it is made of: B = P - K P(k, :), then B - B(:, k) K^T, then + r K K^T.
  const Eigen::Matrix<float, 1, 4> pk_row = P_.row(k);
  P_.noalias() -= gain * pk_row;
  const Vec4 bk_col = P_.col(k);
  P_.noalias() -= bk_col * gain.transpose();
  P_.noalias() += (r * gain) * gain.transpose();
  return true;
}

int KalmanFilter::update(const Observations& z) {
  int used = 0;
  for (size_t i = 0; i < z.size(); ++i) {
    const Observation& o = z[i];
    if (!o.valid || !finite(o.value) || !finite(o.weight) || !(o.weight > 0.0f)) continue;
    const LinearModel& m = p_.model[i];
    const float y = m.apply(o.value);
    const float w = o.weight > 1.0f ? 1.0f : o.weight;
    const int k = state_index_of(i);
    // The larger of prediction and measurement: a wrong small prediction must not make a
    // far measurement look precise, nor a spuriously small measurement look precise.
    const float scale = std::fmax(std::fabs(x_(k)), std::fabs(y));
    const float rel = p_.rel_sd[i] * scale;
    const float r = (m.variance + rel * rel) / w;
    if (!finite(y) || std::fabs(y) > p_.max_abs_measurement || !finite(r) || !(r > 0.0f)) continue;
    const bool gate_on = p_.gate_sigma > 0.0f;
    const float saved_gate = p_.gate_sigma;
    // After too many consecutive rejections, accept one to recover from a wrong state.
    if (gate_on && rejected_run_[i] >= p_.max_rejections) p_.gate_sigma = 0.0f;
    const bool ok = scalar_update(k, y, r, true);
    p_.gate_sigma = saved_gate;
    if (ok) {
      rejected_run_[i] = 0;
      ++used;
      condition();
    } else if (gate_on && rejected_run_[i] < 255) {
      ++rejected_run_[i];
    }
  }
  return used;
}

bool KalmanFilter::observe_speed(float speed_mps) {
  if (!finite(speed_mps) || speed_mps < 0.0f) return false;
  const float saved_gate = p_.gate_sigma;
  p_.gate_sigma = 0.0f;  // odometry is trusted, never gated
  const bool ok = scalar_update(kDistDot, -speed_mps, p_.speed_sd * p_.speed_sd, false);
  p_.gate_sigma = saved_gate;
  if (ok) condition();
  return ok;
}

bool KalmanFilter::update_expansion(float expansion, float baseline_m, float sd_expansion, float inflate) {
  if (!finite(expansion) || !finite(baseline_m) || !(baseline_m > 0.0f) || !finite(sd_expansion) ||
      !(sd_expansion > 0.0f) || !finite(inflate) || !(inflate >= 1.0f))
    return false;
  if (!(expansion > -0.5f && expansion < 1.0f)) return false;  // outside the fit's range
  constexpr float kMinD = 0.2f;  // linearisation points below are raised to this
  const float rel = p_.rel_sd[index_of(MeasureId::dist_ttc)];
  const float d_prior = x_(kDist) > kMinD ? x_(kDist) : kMinD;
  const float p_dd = P_(kDist, kDist);
  // The pseudo-measurement of d at the linearisation point di: y = di + (e - b/di) / h',
  // h' = -b/di^2, with variance r_e / h'^2; the posterior of d alone is then
  // d_prior + P/(P + r) (y - d_prior) (the iterated EKF). Start from the reading itself when
  // it clearly expands (then a prior far off needs no long walk), else from the prior.
  float di = expansion > 2.0f * sd_expansion ? baseline_m / expansion : d_prior;
  float y = d_prior, r = 0.0f;
  for (int it = 0; it < 4; ++it) {
    if (di < kMinD) di = kMinD;
    const float e_pred = baseline_m / di;
    const float slope = -e_pred / di;  // d e / d d
    // The image noise through the linearisation; the model error (walls in the window,
    // turning) as rel_sd of the larger of prior and linearisation point, as update() does
    // (a reading that pulls the filter near must not look precise for being near).
    const float rm = rel * (d_prior > di ? d_prior : di);
    y = di + (expansion - e_pred) / slope;
    r = sd_expansion * sd_expansion * inflate / (slope * slope) + rm * rm;
    if (!finite(y) || !finite(r) || !(r > 0.0f)) return false;
    const float dn = d_prior + p_dd / (p_dd + r) * (y - d_prior);
    if (std::fabs(dn - di) < 1e-3f * di) break;
    di = dn;
  }
  if (std::fabs(y) > p_.max_abs_measurement) return false;
  const bool ok = scalar_update(kDist, y, r, true);
  if (ok) condition();
  return ok;
}

int KalmanFilter::step(float dt_s, const Observations& z, bool gated) {
  predict(dt_s);
  return gated ? 0 : update(z);
}

// Every entry finite: v * 0 is 0 for a finite v and NaN for an infinite or NaN one, so the
// sum of the products is 0 exactly when all are finite (two instructions an entry, no branch).
template <class M>
bool entries_finite(const M& m) {
  constexpr int kSize = M::SizeAtCompileTime;
  static_assert(kSize > 0, "fixed-size matrices only");
  float z = 0.0f;
  const float* d = m.data();
#pragma GCC unroll 16
  for (int i = 0; i < kSize; ++i) z += d[i] * 0.0f;
  return z == 0.0f;
}

void KalmanFilter::condition() {
  bool ok = entries_finite(x_) && entries_finite(P_);
  if (ok) {
    for (int i = 0; i < 4; ++i) {
      float& v = P_(i, i);
      if (v < p_.min_variance) v = p_.min_variance;
      if (v > p_.max_variance) v = p_.max_variance;
    }
    // Symmetrise, and keep every correlation strictly inside (-1, 1) so that P stays
    // positive definite: |c| <= 0.999 sqrt(P_ii P_jj), tested squared (the square root only
    // when the bound is hit).
    constexpr float kMaxCorrelation = 0.999f;
#pragma GCC unroll 4
    for (int i = 0; i < 4; ++i) {
#pragma GCC unroll 4
      for (int j = i + 1; j < 4; ++j) {
        float c = 0.5f * (P_(i, j) + P_(j, i));
        const float vv = P_(i, i) * P_(j, j);
        if (c * c > kMaxCorrelation * kMaxCorrelation * vv) {
          const float lim = kMaxCorrelation * std::sqrt(vv);
          c = c > 0.0f ? lim : -lim;
        }
        P_(i, j) = c;
        P_(j, i) = c;
      }
    }
    if (x_(kDist) < 0.0f) x_(kDist) = 0.0f;  // a distance to the end is never negative
    // Still finite: the clamps keep finite values finite, and a symmetrised pair that
    // overflows to infinity fails the correlation test and becomes +-0.999 sqrt(P_ii P_jj).
  }
  if (!ok) {
    ++nonfinite_resets_;
    reset();
  }
}

float KalmanFilter::heading_sd_deg() const { return std::sqrt(P_(kTheta, kTheta)); }
float KalmanFilter::distance_sd_m() const { return std::sqrt(P_(kDist, kDist)); }

KalmanFilter::ObsMatrix KalmanFilter::observation_matrix() const {
  ObsMatrix m = ObsMatrix::Zero();
  for (size_t i = 0; i < static_cast<size_t>(kMeasures); ++i) {
    const int row = static_cast<int>(i);
    m(row, state_index_of(i)) = 1.0f / p_.model[i].gain;  // validate() keeps gain away from 0
  }
  return m;
}

}  // namespace lrnav
