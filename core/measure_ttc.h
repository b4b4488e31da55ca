// SPDX-License-Identifier: MIT
// Direct time-to-collision from brightness derivatives (section 4.1, eq. 4.1; appendix A,
// eq. A.10; Horn, Fang and Masaki 2007):
//   C = -sum(G Et) / sum(G^2),  G = x Ex + y Ey,  tau = 1 / C,
// with x, y measured from the focus of expansion (the image centre when translating along
// the optical axis) and Ex, Ey, Et estimated on the 2x2x2 cube of two frames (first
// differences averaged over the cube). Without a window and with the FOE at the centre the
// sums are exact integers.
// The cube estimates C at the middle of the frame interval, C = 2 (s - 1) / (s + 1) for an
// expansion s = Z_prev / Z_cur; the returned tau is the time to contact from the current
// frame, tau = dt / (s - 1) = (1/C - 1/2) dt.
// Eq. 4.1 is a first-order (small motion) estimate: it underestimates the expansion when
// pixels move by a good part of a pixel (near the end, or over a long baseline). `refine`
// Gauss-Newton steps correct this: prev is warped by the current scale about the FOE
// (bilinear) and eq. 4.1 is applied again to the residual expansion.
// The sums may be restricted to a window (the end wall: see core/end_wall_ttc.h, which
// explains why the whole-frame sums are dominated by the side walls in a corridor).
// The distance to the end is speed * tau (g1 of section 4.1); ttc_distance_m() computes it,
// and it is the raw value the filter's dist_ttc model maps to metres.
#pragma once

#include <limits>

#include "core/distance_measure.h"
#include "core/frame.h"

namespace lrnav {

struct TtcParams {
  float max_tau_s = 600.0f;  // slower expansion than this (or contraction) is invalid
  // Minimum mean squared G per cube, (grey levels * pixels)^2: below it the window has too
  // little texture for the least-squares fit.
  float min_mean_g2 = 4.0f;
  int refine = 1;  // Gauss-Newton refinements after the direct estimate (0: eq. 4.1 alone)
  // Refinement stops early once a step changes the scale by less than this fraction.
  float refine_tol = 0.002f;
  // Focus of expansion in this frame's pixel coordinates (pixel i's centre is i); NaN: the
  // image centre ((W - 1) / 2, (H - 1) / 2).
  float foe_x = std::numeric_limits<float>::quiet_NaN();
  float foe_y = std::numeric_limits<float>::quiet_NaN();
  // Window in pixel coordinates: a cube counts when its centre lies inside. Default: all.
  float x_min = -1e9f, x_max = 1e9f, y_min = -1e9f, y_max = 1e9f;
  int min_cubes = 6;  // fewer cubes in the window: invalid
};

// The least-squares fit behind measure_ttc: the expansion s = Z_prev / Z_cur of the window
// between the two frames (after the refinement steps; s < 1 is a contraction, kept: a
// filter that takes s itself needs the readings of both signs to stay unbiased) and the
// window's texture, the sum of G^2 of the last pass, which sets the standard error of s:
// var(s) ~ var(Et) / sum(G^2) for noise of variance var(Et) on the temporal derivative.
struct TtcFit {
  bool valid = false;   // frames informative, enough cubes and texture in the window
  float scale = 1.0f;
  float sum_g2 = 0.0f;  // (grey levels per pixel * pixels)^2 summed over the window's cubes
  int cubes = 0;
};
template <int W, int H>
TtcFit fit_ttc(const Frame<W, H>& prev, const Frame<W, H>& cur, const TtcParams& p = {});

// value = tau in seconds from cur to contact; invalid when either frame is black, saturated
// or uniform, dt_s is not positive and finite, the image does not expand, tau > max_tau_s,
// or the window holds too few cubes or too little texture.
template <int W, int H>
DistanceMeasure measure_ttc(const Frame<W, H>& prev, const Frame<W, H>& cur, float dt_s,
                            const TtcParams& p = {});

// g1 = speed * tau: the distance to the end in metres, before calibration.
constexpr DistanceMeasure ttc_distance_m(const DistanceMeasure& tau, float speed_mps) {
  DistanceMeasure d;
  d.valid = tau.valid && speed_mps > 0.0f;
  d.value = d.valid ? tau.value * speed_mps : 0.0f;
  return d;
}

}  // namespace lrnav
