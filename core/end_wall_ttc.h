// SPDX-License-Identifier: MIT
// Time-to-collision of the END WALL (section 4.1, eq. 4.1 applied where it holds).
// Eq. 4.1 summed over a whole corridor image does not measure the distance to the end: for
// forward motion every scene point moves radially at (image radius) * speed / depth, and the
// side walls, floor and ceiling at the image edges are 1-3 m away whatever the end distance,
// so they move ~0.7 px per frame at 32x24 and dominate the sums; the whole-frame tau saturates
// at a few metres beyond ~6 m (docs/algorithms/distance.md has the figures). The end wall is
// the only plane perpendicular to the motion, and in the image it is the rectangle around the
// vanishing point of half-width f (w/2) / d, reaching f h_up / d above and f h_cam / d below
// the horizon. EndWallTtc restricts eq. 4.1 to that rectangle (scaled by window_scale, at
// least min_half_px), predicted from the filter's distance, and picks from a short history of
// frames a baseline over which the end wall grows by about `expansion` (2-8 frames at
// 0.4 m/s and 4 fps), since its pixels move only ~0.04 px per frame at 10 m.
// Feeding back the filter's distance is stable from above, not from below: a too-large
// prediction gives a smaller window that still sees only the end wall, a too-small one a
// window that takes in the walls and reads too near, so the window is sized for the
// prediction plus window_sd of its standard deviations; start the filter far (d0 ~ 30 m).
// No heap: the history is a fixed ring of kEndWallHistory frames inside the object.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "core/distance_measure.h"
#include "core/frame.h"
#include "core/measure_ttc.h"

namespace lrnav {

inline constexpr int kEndWallHistory = 16;

struct EndWallParams {
  float hfov_deg = 56.0f;
  float corridor_width_m = 2.5f;        // assumed corridor width (the renders: 2.0-2.9 m)
  float ceiling_above_camera_m = 2.3f;  // assumed ceiling height minus camera height
  float camera_height_m = 0.45f;        // the floor's distance below the optical axis
  float window_scale = 1.3f;            // window / predicted end-wall rectangle
  float min_half_px = 3.0f;             // smallest half-size, 32-pixel units
  float expansion = 0.05f;              // wanted Z_prev / Z_cur - 1 over the baseline
  float max_baseline_s = 2.0f;
  float min_distance_m = 0.5f;          // predictions below are raised to this
  // true: the focus of expansion is the vanishing point (the camera moves along the
  // corridor axis, as in the render set); false: the image centre (the robot moves along
  // its optical axis, turned by its heading).
  bool foe_at_vp = true;
  float window_sd = 0.5f;  // the window is sized for d_pred + window_sd * d_sd (was 1; see distance.md)
  int refine = 2;
  float refine_tol = 0.002f;
  // Near the end (measure_travel with a predicted distance below refine_near_m) up to
  // refine_near Gauss-Newton steps: each step recovers only part of the expansion the one
  // before missed (the end wall's edges are blurred over a pixel or two at 32x24), so two
  // steps left the near readings about 7 % short (too far) and the filter about 1 m high at
  // 2-4 m (tests/explore/distance_drive; docs/algorithms/distance.md). Far away the
  // expansions are small and the extra steps would only fit noise. refine_near_m 0 = off.
  // (The steps stop early at refine_tol, so converged fits cost no more.)
  int refine_near = 6;
  float refine_near_m = 12.0f;
  float min_mean_g2 = 4.0f;
  // Baselines by travelled distance (push() with travel, measure_travel()): the history
  // keeps frames at least push_spacing_m of travel apart (0.1 m is the render set's frame
  // spacing at 0.4 m/s and 4 fps, so there every frame is kept; at 30 Hz every fourth), and
  // the reference is the stored frame whose travel back is closest to expansion * d, at least
  // min_baseline_m and at most max_baseline_m back (and max_baseline_s old).
  float push_spacing_m = 0.09f;
  float min_baseline_m = 0.08f;
  float max_baseline_m = 1.6f;
  // Standard error of the expansion: sd(s)^2 = (et_noise)^2 / sum G^2 + expansion_sd_floor^2.
  // The first term is the least-squares error for noise of et_noise grey levels on the
  // temporal derivative; the sensor noise alone (sigma 2.5, about 1.8 on a cube's mean
  // difference) would give ~2, but the readings of open-loop drives in the simulator at 30 Hz
  // (tests/explore/distance_drive) scatter about 5 times more (heading wobble, walls at the
  // window's edge, interpolation), and have a floor: et_noise 12.5 and 0.008 give a median
  // |error| / sd of 0.7-0.85 within 10 m (0.67 for a Gaussian).
  float et_noise = 12.5f;
  float expansion_sd_floor = 0.008f;
};

// The end wall's expansion between a stored frame and the current one, for a filter that
// observes it directly (KalmanFilter::update_expansion): expansion = s - 1 = baseline_m / d
// for an end wall d metres ahead of the current frame. Either sign is kept (a far wall's
// readings scatter about a small positive value; dropping the negative ones, as a time to
// contact must, would bias the rest towards near walls).
struct EndWallReading {
  bool valid = false;
  float expansion = 0.0f;     // s - 1
  float sd_expansion = 0.0f;  // its standard error from the window's texture
  float baseline_m = 0.0f;    // travel between the two frames
  float baseline_s = 0.0f;    // their time apart
  // baseline_m / expansion when expanding (the distance this frame alone reads), else 0.
  float distance_m() const { return expansion > 0.0f ? baseline_m / expansion : 0.0f; }
};

template <int W, int H>
class EndWallTtc {
 public:
  EndWallTtc() = default;

  // Forget the history (new corridor, after a turn, after a gap in the frames).
  void reset();
  // Every frame, gated or not, in time order (t_us increasing; an older frame resets).
  void push(const Frame<W, H>& frame, int64_t t_us);
  // The same with the odometric travel (metres, non-decreasing) at the frame: the newest
  // frame is always held, older ones only at least p.push_spacing_m of travel apart.
  void push(const Frame<W, H>& frame, int64_t t_us, float travel_m, const EndWallParams& p);
  // The end wall's expansion from the stored frame closest to expansion * d of travel back
  // to the newest frame (baselines by travel: the reading does not depend on the frame rate
  // or on speed changes within the baseline). d_pred_m, d_sd_m and vp_col32 as in measure().
  EndWallReading measure_travel(float d_pred_m, float d_sd_m, float vp_col32, const EndWallParams& p,
                                float horizon_row = std::numeric_limits<float>::quiet_NaN()) const;
  // tau in seconds from the newest pushed frame to contact with the end wall.
  //   d_pred_m    the filter's predicted distance, d_sd_m its standard deviation (they set
  //               the window and the baseline)
  //   speed_mps   forward speed (sets the baseline; not moving: invalid)
  //   vp_col32    column of the vanishing point in 32-pixel coordinates (pixel i's centre i)
  //   horizon_row row of the horizon in this frame's pixels; NaN: (H - 1) / 2 (level camera)
  DistanceMeasure measure(float d_pred_m, float d_sd_m, float speed_mps, float vp_col32, const EndWallParams& p,
                          float horizon_row = std::numeric_limits<float>::quiet_NaN()) const;

  int size() const { return count_; }
  // The baseline (seconds) and window that the last measure() used, for logs and tests.
  float last_baseline_s() const { return last_baseline_s_; }
  const TtcParams& last_window() const { return last_ttc_; }

 private:
  std::array<Frame<W, H>, kEndWallHistory> ring_{};
  std::array<int64_t, kEndWallHistory> t_us_{};
  std::array<float, kEndWallHistory> travel_m_{};
  int head_ = 0;   // index of the newest frame
  int count_ = 0;  // frames held
  DistanceMeasure measure_window(int best, float best_age, float d, float vp_col32, const EndWallParams& p,
                                 float horizon_row) const;
  TtcParams window(float d, float vp_col32, const EndWallParams& p, float horizon_row) const;

  mutable float last_baseline_s_ = 0.0f;
  mutable TtcParams last_ttc_{};
  // The focal length in 32-pixel units, 16 / tan(hfov / 2), for the field of view it was last
  // computed for (a tanf is ~600 instructions; the field of view does not change per frame).
  mutable float f32_hfov_deg_ = 0.0f;
  mutable float f32_ = 0.0f;
};

}  // namespace lrnav
