// SPDX-License-Identifier: MIT
#include "core/perception.h"

#include <cmath>

#include "core/frame_entropy.h"
#include "core/frame_sizes.h"
#include "core/frame_stats.h"
#include "core/measure_entropy.h"
#include "core/measure_entropy_diff.h"
#include "core/measure_jeffrey.h"
#include "core/measure_lights.h"
#include "core/measure_phase.h"
#include "core/measure_symmetry.h"
#include "core/measure_ttc.h"
#include "core/end_wall_ttc.h"
#include "core/measure_vanishing_point.h"

namespace lrnav {

namespace {

// The distance measures' validity test is the frames' informative() test (see process()).
static_assert(kDistanceMinRange == kMinInformativeRange, "distance_informative() == informative()");

bool finite_positive(float v) { return std::isfinite(v) && v > 0.0f; }

KalmanParams kalman_params_from(const Calibration& cal) {
  KalmanParams k = table_5_1_params();
  k.model = cal.model;
  k.sigma_u_theta = cal.filter.sigma_u_theta;
  k.sigma_u_d = cal.filter.sigma_u_d;
  k.d0_m = cal.filter.d0_m;
  k.sd_theta0 = cal.filter.sd_theta0;
  k.sd_d0 = cal.filter.sd_d0;
  k.gate_sigma = cal.filter.gate_sigma;
  k.sigma_w_theta = cal.filter.sigma_w_theta;
  k.sigma_w_d = cal.filter.sigma_w_d;
  k.sd_d_dot0 = cal.filter.sd_d_dot0;
  k.speed_sd = cal.filter.speed_sd;
  k.huber_k = cal.filter.huber_k;
  k.rel_sd = cal.rel_sd;
  return k;
}

}  // namespace

bool fuse_headings(const std::array<float, kHeadingMeasures>& heading_deg,
                   const std::array<bool, kHeadingMeasures>& valid,
                   const std::array<float, kHeadingMeasures>& weight,
                   const std::array<float, kHeadingMeasures>& sigma_deg, float outlier_sigma,
                   float outlier_floor_deg, float& fused, std::array<bool, kHeadingMeasures>& used) {
  used.fill(false);
  // Weighted median: sort the valid measures by heading (insertion sort of at most 5).
  std::array<int, kHeadingMeasures> idx{};
  int n = 0;
  float wsum = 0.0f;
  for (int i = 0; i < kHeadingMeasures; ++i) {
    if (!valid[i] || !std::isfinite(heading_deg[i]) || !(weight[i] > 0.0f)) continue;
    idx[n++] = i;
    wsum += weight[i];
  }
  if (n == 0 || !(wsum > 0.0f)) return false;
  for (int a = 1; a < n; ++a)
    for (int b = a; b > 0 && heading_deg[idx[b]] < heading_deg[idx[b - 1]]; --b) {
      const int t = idx[b]; idx[b] = idx[b - 1]; idx[b - 1] = t;
    }
  float median = heading_deg[idx[n - 1]];
  float cum = 0.0f;
  for (int a = 0; a < n; ++a) {
    const float w = weight[idx[a]];
    if (cum + w >= 0.5f * wsum) {
      // Exactly half the weight on either side: midway between the two middle values.
      if (cum + w == 0.5f * wsum && a + 1 < n) median = 0.5f * (heading_deg[idx[a]] + heading_deg[idx[a + 1]]);
      else median = heading_deg[idx[a]];
      break;
    }
    cum += w;
  }
  // Weighted mean of the measures that agree with the median.
  float s = 0.0f, ws = 0.0f;
  for (int a = 0; a < n; ++a) {
    const int i = idx[a];
    float gate = outlier_sigma * sigma_deg[i];
    if (!(gate >= outlier_floor_deg)) gate = outlier_floor_deg;
    if (std::fabs(heading_deg[i] - median) > gate) continue;
    used[i] = true;
    s += weight[i] * heading_deg[i];
    ws += weight[i];
  }
  fused = ws > 0.0f ? s / ws : median;
  return std::isfinite(fused);
}

template <int W, int H>
Status Perception<W, H>::init(const PerceptionConfig& cfg, const Calibration& cal) {
  initialised_ = false;
  if (!(cfg.hfov_deg > 10.0f && cfg.hfov_deg < 170.0f)) return Errc::invalid_argument;
  if (!(std::isfinite(cfg.gate_fraction) && cfg.gate_fraction >= 0.0f && cfg.gate_fraction < 1.0f))
    return Errc::invalid_argument;
  if (!std::isfinite(cfg.horizon_row) || cfg.horizon_row > static_cast<float>(H - 1))
    return Errc::invalid_argument;
  if (!(std::isfinite(cfg.near_end_m) && cfg.near_end_m >= 0.0f)) return Errc::invalid_argument;
  if (!(std::isfinite(cfg.ttc_correlation) && cfg.ttc_correlation >= 0.0f)) return Errc::invalid_argument;
  if (!(std::isfinite(cfg.ttc_min_speed_mps) && cfg.ttc_min_speed_mps >= 0.0f)) return Errc::invalid_argument;
  if (!(std::isfinite(cfg.distance_valid_sd_m) && cfg.distance_valid_sd_m >= 0.0f)) return Errc::invalid_argument;
  if (!(std::isfinite(cfg.distance_valid_rel) && cfg.distance_valid_rel >= 0.0f)) return Errc::invalid_argument;
  for (const LinearModel& m : cal.model) {
    if (!std::isfinite(m.gain) || m.gain == 0.0f || !std::isfinite(m.offset) || !finite_positive(m.variance))
      return Errc::invalid_argument;
  }
  if (!finite_positive(cal.filter.outlier_sigma) || !finite_positive(cal.filter.outlier_floor_deg))
    return Errc::invalid_argument;
  const KalmanParams kp = kalman_params_from(cal);
  if (Status s = kf_.configure(kp); !s.ok()) return s;
  cfg_ = cfg;
  cal_ = cal;
  end_wall_params_ = cfg.end_wall;
  end_wall_params_.hfov_deg = cfg.hfov_deg;
  GateParams gp;
  gp.enabled = cfg.gate_enabled;
  gp.threshold = cfg.gate_fraction;
  gp.max_skips = cfg.gate_max_skips;
  gate_.set_params(gp);
  cal_.hfov_deg = cfg.hfov_deg;
  if (cfg_.horizon_row < 0.0f) cfg_.horizon_row = 0.5f * static_cast<float>(H - 1);
  initialised_ = true;
  reset();
  return {};
}

template <int W, int H>
void Perception<W, H>::reset() {
  gate_.reset();
  has_last_t_ = false;
  has_prev_frame_ = false;
  kf_.reset();
  end_wall_.reset();
  travel_m_ = 0.0f;
  last_update_travel_m_ = 0.0f;
  has_ttc_update_ = false;
  out_ = PerceptionOutput{};
}

template <int W, int H>
void Perception<W, H>::reset_heading() {
  gate_.reset();
  has_last_t_ = false;
  has_prev_frame_ = false;
  kf_.reset_heading();
  end_wall_.reset();  // the frames before the turn were taken at another heading
  const bool valid = out_.distance_valid;
  out_ = PerceptionOutput{};
  out_.distance_valid = valid;
  out_.distance_m = kf_.distance_m();
}

template <int W, int H>
const PerceptionOutput& Perception<W, H>::process(const Frame<W, H>& frame, int64_t t_us, float speed_mps) {
  PerceptionOutput& o = out_;
  o.valid = false;
  o.gated = false;
  o.heading_raw_valid = false;
  for (ColumnEstimate& c : o.col) c = ColumnEstimate{};
  o.col_used.fill(false);
  o.col_heading_deg.fill(0.0f);
  o.dist_valid.fill(false);
  o.dist_m.fill(0.0f);
  o.dist_raw.fill(0.0f);
  o.expansion_valid = false;
  if (!initialised_) return o;

  // Statistics and every pixel's bin in one pass. The gate decides on the entropy of every
  // kGateRowStep-th row (half the histogram's increments on a gated frame); a frame it lets
  // through gets the whole histogram, kept for the next processed frame's Jeffrey divergence
  // and entropy difference, and its entropy.
  FrameStats st;
  FrameBins<W, H> bins;
  frame_stats_bins(frame, st, bins);
  FrameHistogram hist = histogram_of_rows<W, H>(bins, 0, kGateRowStep<H>);
  const float gate_stat = frame_histogram_entropy_bits<W, H>(hist);
  const auto whole_histogram = [&] {
    if constexpr (kGateRowStep<H> > 1) {
      static_assert(kGateRowStep<H> == 2, "the other rows are the odd ones");
      hist = histogram_sum(hist, histogram_of_rows<W, H>(bins, 1, 2));
      o.entropy = frame_histogram_entropy_bits<W, H>(hist);
    } else {
      o.entropy = gate_stat;
    }
  };
  // dt since the last frame the filter saw; a clock step backwards counts as 0.
  float dt = 0.0f;
  if (has_last_t_ && t_us > last_t_us_) dt = static_cast<float>(t_us - last_t_us_) * 1e-6f;
  if (!std::isfinite(speed_mps) || speed_mps < 0.0f) speed_mps = 0.0f;

  const auto finish = [&] {
    o.heading_deg = kf_.heading_deg();
    o.distance_m = kf_.distance_m();
    o.heading_sigma_deg = kf_.heading_sd_deg();
    if (!std::isfinite(o.heading_deg)) o.heading_deg = 0.0f;
    if (!std::isfinite(o.distance_m)) o.distance_m = 0.0f;
    if (!std::isfinite(o.heading_sigma_deg)) o.heading_sigma_deg = 0.0f;
  };

  if (!informative(st)) {
    // Black, saturated or uniform: measures invalid, filter untouched.
    whole_histogram();
    finish();
    return o;
  }

  travel_m_ += speed_mps * dt;
  // Every informative frame, gated or not (by travel: the newest always, older ones spaced).
  if (cfg_.ttc_by_travel) end_wall_.push(frame, t_us, travel_m_, end_wall_params_);
  else end_wall_.push(frame, t_us);
  if (gate_.decide(gate_stat) == GateDecision::skip) {
    o.gated = true;
    // The entropy of the gate's reference frame moved by the change of the gate's statistic
    // (less than gate_fraction of the first frame's, or the frame would not be skipped).
    o.entropy = gate_ref_entropy_ + (gate_stat - gate_ref_stat_);
    // kf_.step(dt, z, /*gated=*/true) and observe_speed(), with one condition() for both.
    kf_.predict_observe_speed(dt, speed_mps);
    last_t_us_ = t_us;
    has_last_t_ = true;
    o.valid = true;
    finish();
    return o;
  }

  whole_histogram();
  gate_ref_stat_ = gate_stat;  // the gate's new reference (decide() returned process)
  gate_ref_entropy_ = o.entropy;

  // The five heading measures.
  const float hr = cfg_.horizon_row;
  o.col[index_of(MeasureId::col_entropy)] = measure_entropy(frame, st);
  // The symmetry and the self-similarity share one quantisation of the frame.
  QuantisedFrame<W, H> qf;
  quantise_mi(frame, st, qf);
  o.col[index_of(MeasureId::col_symmetry)] = measure_symmetry(qf, st);
  o.col[index_of(MeasureId::col_phase)] = measure_phase(frame, st, hr);
  o.col[index_of(MeasureId::col_vp)] = measure_vanishing_point(frame, qf, st, hr);
  o.col[index_of(MeasureId::col_lights)] = measure_lights(frame, st, cfg_.lights, hr);

  Observations z{};
  std::array<float, kHeadingMeasures> psi{}, weight{}, sigma{};
  std::array<bool, kHeadingMeasures> hv{};
  for (int i = 0; i < kHeadingMeasures; ++i) {
    const ColumnEstimate& c = o.col[i];
    const LinearModel& m = cal_.model[i];
    hv[i] = c.valid && std::isfinite(c.col);
    if (!hv[i]) continue;
    psi[i] = pinhole_heading_deg(c.col, cal_.hfov_deg);
    o.col_heading_deg[i] = m.apply(psi[i]);
    sigma[i] = std::sqrt(m.variance);
    weight[i] = 1.0f / m.variance;
  }
  float fused = 0.0f;
  o.heading_raw_valid = fuse_headings(o.col_heading_deg, hv, weight, sigma, cal_.filter.outlier_sigma,
                                      cal_.filter.outlier_floor_deg, fused, o.col_used);
  o.heading_raw_deg = o.heading_raw_valid ? fused : 0.0f;

  // The three distance measures. Time-to-collision is that of the end wall (core/end_wall_ttc.h),
  // in a window about the vanishing point sized from the filter's predicted distance; the
  // Jeffrey divergence and the entropy difference compare with the last processed frame.
  kf_.predict(dt);
  EndWallReading ew{};
  {
    const float f32 = 16.0f / std::tan(0.5f * cal_.hfov_deg * 0.0174532925f);
    const float h = o.heading_raw_valid ? o.heading_raw_deg : kf_.heading_deg();
    float vp_col32 = 15.5f - f32 * std::tan(h * 0.0174532925f);
    if (!std::isfinite(vp_col32)) vp_col32 = 15.5f;
    const float hr32 = hr;  // horizon row in this frame's pixels
    DistanceMeasure dm[kDistanceMeasures] = {};
    if (cfg_.ttc_by_travel) {
      if (speed_mps >= cfg_.ttc_min_speed_mps)
        ew = end_wall_.measure_travel(kf_.distance_m(), kf_.distance_sd_m(), vp_col32, end_wall_params_, hr32);
      // Logged as the distance this frame alone reads (the filter takes the expansion).
      if (ew.valid && ew.expansion > 0.0f) {
        o.dist_valid[0] = true;
        o.dist_raw[0] = ew.distance_m();
        o.dist_m[0] = cal_.model[index_of(MeasureId::dist_ttc)].apply(o.dist_raw[0]);
      }
    } else {
      dm[0] = ttc_distance_m(end_wall_.measure(kf_.distance_m(), kf_.distance_sd_m(), speed_mps, vp_col32,
                                               end_wall_params_, hr32),
                             speed_mps);
    }
    if (has_prev_frame_ && t_us > prev_frame_t_us_) {
      // measure_jeffrey(prev, cur) and measure_entropy_diff(prev, cur) without recomputing
      // either histogram: both frames passed informative() (the range test of
      // distance_informative()), and the previous frame's histogram and entropy are kept.
      dm[1] = jeffrey_divergence(prev_hist_, hist);
      dm[2] = entropy_difference(prev_entropy_, o.entropy);
    }
    for (int k = 0; k < kDistanceMeasures; ++k) {
      const size_t i = static_cast<size_t>(kHeadingMeasures + k);
      if (!dm[k].valid || !std::isfinite(dm[k].value)) continue;
      const float metres = cal_.model[i].apply(dm[k].value);
      if (!std::isfinite(metres)) continue;
      o.dist_valid[k] = true;
      o.dist_m[k] = metres;
      o.dist_raw[k] = dm[k].value;
      z[i].valid = true;
      z[i].value = dm[k].value;
      z[i].weight = 1.0f;
    }
  }

  // Heading observations, de-weighted near the end wall (PerceptionConfig::near_end_m).
  float hw = 1.0f;
  const float dp = kf_.distance_m();
  if (cfg_.near_end_m > 0.0f && std::isfinite(dp) && dp < cfg_.near_end_m) {
    const float r = dp > 0.0f ? dp / cfg_.near_end_m : 0.0f;
    hw = r * r * r * r;
  }
  for (int i = 0; i < kHeadingMeasures; ++i) {
    z[i].valid = o.col_used[i] && hw > 1e-4f;
    z[i].value = psi[i];
    z[i].weight = hw;
  }
  kf_.update(z);
  if (ew.valid) {
    o.expansion_valid = true;
    o.expansion = ew.expansion;
    o.expansion_sd = ew.sd_expansion;
    o.expansion_baseline_m = ew.baseline_m;
    const float since = travel_m_ - last_update_travel_m_;
    float inflate = 1.0f;
    if (cfg_.ttc_correlation > 0.0f && has_ttc_update_)
      inflate = std::fmax(1.0f, cfg_.ttc_correlation * ew.baseline_m / std::fmax(since, 1e-3f));
    if (kf_.update_expansion(ew.expansion, ew.baseline_m, ew.sd_expansion, inflate)) {
      has_ttc_update_ = true;
      last_update_travel_m_ = travel_m_;
    }
  }
  kf_.observe_speed(speed_mps);
  last_t_us_ = t_us;
  has_last_t_ = true;
  prev_hist_ = hist;
  prev_entropy_ = o.entropy;
  prev_frame_t_us_ = t_us;
  has_prev_frame_ = true;

  o.valid = true;
  o.heading_valid = o.heading_valid || o.heading_raw_valid;
  if (cfg_.ttc_by_travel) {
    // Only on enough evidence: the filter's spread small for the distance it reads.
    const float d = kf_.distance_m(), sd = kf_.distance_sd_m();
    o.distance_valid = has_ttc_update_ && std::isfinite(d) && std::isfinite(sd) &&
                       sd <= cfg_.distance_valid_sd_m + cfg_.distance_valid_rel * d;
  } else {
    o.distance_valid = o.distance_valid || o.dist_valid[0] || o.dist_valid[1] || o.dist_valid[2];
  }
  finish();
  return o;
}

#define LRNAV_INSTANTIATE(W, H) template class Perception<W, H>;
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
