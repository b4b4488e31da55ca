// SPDX-License-Identifier: MIT
// End-wall time-to-collision. See end_wall_ttc.h.
#include "core/end_wall_ttc.h"

#include <cmath>

#include "core/frame_sizes.h"

namespace lrnav {

template <int W, int H>
void EndWallTtc<W, H>::reset() {
  head_ = 0;
  count_ = 0;
}

template <int W, int H>
void EndWallTtc<W, H>::push(const Frame<W, H>& frame, int64_t t_us) {
  if (count_ > 0 && t_us <= t_us_[static_cast<size_t>(head_)]) reset();  // time went back
  head_ = (head_ + 1) % kEndWallHistory;
  ring_[static_cast<size_t>(head_)] = frame;
  t_us_[static_cast<size_t>(head_)] = t_us;
  travel_m_[static_cast<size_t>(head_)] = 0.0f;
  if (count_ < kEndWallHistory) ++count_;
}

template <int W, int H>
void EndWallTtc<W, H>::push(const Frame<W, H>& frame, int64_t t_us, float travel_m, const EndWallParams& p) {
  if (count_ > 0 && (t_us <= t_us_[static_cast<size_t>(head_)] || !std::isfinite(travel_m) ||
                     travel_m < travel_m_[static_cast<size_t>(head_)]))
    reset();  // time or travel went back
  // The newest frame is held in the head slot; it stays there (the next frame takes a new
  // slot) only once it is push_spacing_m beyond the frame before it.
  bool overwrite = false;
  if (count_ >= 2) {
    const int prev = (head_ - 1 + kEndWallHistory) % kEndWallHistory;
    overwrite = travel_m_[static_cast<size_t>(head_)] - travel_m_[static_cast<size_t>(prev)] < p.push_spacing_m;
  }
  if (!overwrite) {
    head_ = (head_ + 1) % kEndWallHistory;
    if (count_ < kEndWallHistory) ++count_;
  }
  ring_[static_cast<size_t>(head_)] = frame;
  t_us_[static_cast<size_t>(head_)] = t_us;
  travel_m_[static_cast<size_t>(head_)] = travel_m;
}

template <int W, int H>
EndWallReading EndWallTtc<W, H>::measure_travel(float d_pred_m, float d_sd_m, float vp_col32, const EndWallParams& p,
                                                float horizon_row) const {
  last_baseline_s_ = 0.0f;
  EndWallReading r;
  if (count_ < 2 || !std::isfinite(vp_col32)) return r;
  if (!(p.hfov_deg > 1.0f && p.hfov_deg < 179.0f)) return r;
  const float sd = std::isfinite(d_sd_m) && d_sd_m > 0.0f ? d_sd_m : 0.0f;
  const float dw = d_pred_m + p.window_sd * sd;
  const float d = std::isfinite(dw) && dw > p.min_distance_m ? dw : p.min_distance_m;
  const float want_m = std::fmin(p.expansion * d, p.max_baseline_m);
  const size_t h = static_cast<size_t>(head_);
  int best = -1;
  float best_err = 0.0f, best_b = 0.0f, best_age = 0.0f;
  for (int k = 1; k < count_; ++k) {
    const size_t idx = static_cast<size_t>((head_ - k + kEndWallHistory) % kEndWallHistory);
    const float b = travel_m_[h] - travel_m_[idx];
    const float age = static_cast<float>(t_us_[h] - t_us_[idx]) * 1e-6f;
    if (age > p.max_baseline_s || b > p.max_baseline_m) break;
    if (b < p.min_baseline_m) continue;
    const float err = std::fabs(b - want_m);
    if (best < 0 || err < best_err) {
      best = static_cast<int>(idx);
      best_err = err;
      best_b = b;
      best_age = age;
    }
  }
  if (best < 0 || !(best_age > 0.0f)) return r;
  TtcParams t = window(d, vp_col32, p, horizon_row);
  if (p.refine_near_m > 0.0f && d_pred_m < p.refine_near_m && p.refine_near > t.refine) t.refine = p.refine_near;
  last_ttc_ = t;
  last_baseline_s_ = best_age;
  const TtcFit f = fit_ttc(ring_[static_cast<size_t>(best)], ring_[h], t);
  if (!f.valid || !(f.sum_g2 > 0.0f)) return r;
  r.valid = true;
  r.expansion = f.scale - 1.0f;
  r.sd_expansion = std::sqrt(p.et_noise * p.et_noise / f.sum_g2 + p.expansion_sd_floor * p.expansion_sd_floor);
  r.baseline_m = best_b;
  r.baseline_s = best_age;
  return r;
}

template <int W, int H>
DistanceMeasure EndWallTtc<W, H>::measure(float d_pred_m, float d_sd_m, float speed_mps, float vp_col32,
                                          const EndWallParams& p, float horizon_row) const {
  last_baseline_s_ = 0.0f;
  if (count_ < 2 || !std::isfinite(speed_mps) || !(speed_mps > 0.0f) || !std::isfinite(vp_col32)) return {};
  if (!(p.hfov_deg > 1.0f && p.hfov_deg < 179.0f)) return {};
  const float sd = std::isfinite(d_sd_m) && d_sd_m > 0.0f ? d_sd_m : 0.0f;
  const float dw = d_pred_m + p.window_sd * sd;
  const float d = std::isfinite(dw) && dw > p.min_distance_m ? dw : p.min_distance_m;

  // Baseline: the stored frame whose age is closest to expansion * d / speed (at most
  // max_baseline_s, at least the previous frame).
  const float want_s = std::fmin(p.expansion * d / speed_mps, p.max_baseline_s);
  const int64_t now = t_us_[static_cast<size_t>(head_)];
  int best = -1;
  float best_err = 0.0f;
  float best_age = 0.0f;
  for (int k = 1; k < count_; ++k) {
    const int idx = (head_ - k + kEndWallHistory) % kEndWallHistory;
    const float age = static_cast<float>(now - t_us_[static_cast<size_t>(idx)]) * 1e-6f;
    if (age > p.max_baseline_s && best >= 0) break;
    const float err = std::fabs(age - want_s);
    if (best < 0 || err < best_err) {
      best = idx;
      best_err = err;
      best_age = age;
    }
  }
  if (best < 0 || !(best_age > 0.0f)) return {};

  return measure_window(best, best_age, d, vp_col32, p, horizon_row);
}

template <int W, int H>
DistanceMeasure EndWallTtc<W, H>::measure_window(int best, float best_age, float d, float vp_col32,
                                                 const EndWallParams& p, float horizon_row) const {
  const TtcParams t = window(d, vp_col32, p, horizon_row);
  last_ttc_ = t;
  last_baseline_s_ = best_age;
  return measure_ttc(ring_[static_cast<size_t>(best)], ring_[static_cast<size_t>(head_)], best_age, t);
}

template <int W, int H>
TtcParams EndWallTtc<W, H>::window(float d, float vp_col32, const EndWallParams& p, float horizon_row) const {
  // Window about the vanishing point, in this frame's pixel coordinates.
  constexpr float kDegToRad = 0.017453292519943295f;
  const float unit = static_cast<float>(W) / 32.0f;  // frame pixels per 32-pixel unit
  if (!(p.hfov_deg == f32_hfov_deg_)) {
    f32_ = 16.0f / std::tan(0.5f * p.hfov_deg * kDegToRad);
    f32_hfov_deg_ = p.hfov_deg;
  }
  const float f32 = f32_;
  const float k = p.window_scale * f32 / d;
  const float half = std::fmax(p.min_half_px, k * 0.5f * p.corridor_width_m) * unit;
  const float up = std::fmax(p.min_half_px, k * p.ceiling_above_camera_m) * unit;
  const float down = std::fmax(0.5f * p.min_half_px, k * p.camera_height_m) * unit;
  const float vx = (vp_col32 + 0.5f) * unit - 0.5f;
  const float hy = std::isfinite(horizon_row) ? horizon_row : 0.5f * static_cast<float>(H - 1);

  TtcParams t;
  t.refine = p.refine;
  t.refine_tol = p.refine_tol;
  t.min_mean_g2 = p.min_mean_g2;
  t.foe_x = p.foe_at_vp ? vx : std::numeric_limits<float>::quiet_NaN();
  t.foe_y = hy;
  t.x_min = vx - half;
  t.x_max = vx + half;
  t.y_min = hy - up;
  t.y_max = hy + down;
  return t;
}

#define LRNAV_INSTANTIATE_END_WALL(W, H) template class EndWallTtc<W, H>;
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE_END_WALL)
#undef LRNAV_INSTANTIATE_END_WALL

}  // namespace lrnav
