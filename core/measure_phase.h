// SPDX-License-Identifier: MIT
// Heading measure 3: aggregate Sobel phase (section 3.3), refined.
// The dissertation sums the Sobel gradient phase phi(x, y) over each vertical slice and takes
// the column where the phases of the left and right sides balance (argmin AP(x)): the edges
// of a corridor point down its length, towards the vanishing point. We keep the cue (Sobel
// phases, aggregated over the frame) but aggregate them by how well they agree with each
// candidate centre column xv on the horizon row y_h (the camera is level):
//   1. Sobel (gx, gy) at every interior pixel; the edge orientation is taken from the 3x3
//      structure tensor J = sum [gx^2, gx gy; gx gy, gy^2] (phase 0.5 atan2(2Jxy, Jxx - Jyy),
//      far steadier than one pixel's phase on a 32x24 frame), its coherence
//      c = sqrt((Jxx - Jyy)^2 + 4 Jxy^2) / (Jxx + Jyy) in [0, 1].
//   2. Edge pixels: |g| >= max(30, 0.15 max |g|); near-vertical edges (within 15 deg: door
//      frames, no heading information), near-horizontal ones (within 10 deg) and pixels
//      within 1.5 rows of the horizon are left out.
//   3. AP(xv) = sum_edge |g| c k(sin a), a the angle between the edge direction and the ray
//      from the pixel to (xv, y_h), k(s) = max(0, 1 - (s / s0)^2), s0 = sin 12 deg.
//   4. Column = argmax AP over a 1-pixel grid, refined on a 0.125-pixel grid within +-1/2 pixel
//      and by a parabola. Confidence = the share of edge weight that agrees at the peak.
// docs/algorithms/heading.md explains why this replaces the slice sum.
#pragma once

#include <array>
#include <cstdint>

#include "core/column_estimate.h"
#include "core/frame.h"
#include "core/frame_stats.h"

namespace lrnav {

// The edge pixels that vote. For edge k at column x[k], lever L = y_h - y (|L| >= 1.5), the
// line along its edge crosses the horizon row at x[k] + uc[k]; with u = xv - x[k] its vote is
//   k(xv) = 1 - f[k] (u - uc[k])^2 / (u^2 + L^2),   f = ey^2 / s0^2,
// which is exactly 1 - sin^2(a) / s0^2 of step 3 (the cross product of the edge direction
// (ex, ey) and the ray (u, L) is -ey (u - uc)). It is positive only for xv in [lo, hi] (the
// roots of a quadratic; the whole row when the edge is within 12 deg of horizontal).
template <int W, int H>
struct PhaseEdges {
  static constexpr int kCapacity = (W - 2) * (H - 2);
  static_assert(kCapacity % 4 == 0, "the edge stage works on groups of four");
  // The first n are set (n <= kCapacity: border pixels have no gradient); phase_edges pads
  // them to a multiple of four with edges of no weight and an empty support (lo > hi).
  std::array<float, kCapacity> x, lever2, uc, f, w, lo, hi;
  // The whole columns of the support inside the frame (c1 < c0: none), for phase_profile.
  std::array<int16_t, kCapacity> c0, c1;
  // u0 = c0 - x, the offset from the edge to its first whole column (phase_profile's start).
  std::array<float, kCapacity> u0;
  int n = 0;
  float total = 0.0f;
};

template <int W, int H>
void phase_edges(const Frame<W, H>& f, float horizon_row, PhaseEdges<W, H>& e);

// AP(xv) for a candidate column xv (W-pixel coordinates), summed over every edge.
template <int W, int H>
float phase_score(const PhaseEdges<W, H>& e, float horizon_row, float xv);

// AP at every whole column 0 .. W-1; each edge adds its vote only to the columns of its
// support [lo, hi] (about 5 of 32 on the renders) instead of being scored against all.
template <int W, int H>
void phase_profile(const PhaseEdges<W, H>& e, std::array<float, W>& out);

// horizon_row in W x H pixel coordinates; (H - 1) / 2 for a level camera.
template <int W, int H>
ColumnEstimate measure_phase(const Frame<W, H>& f, const FrameStats& st, float horizon_row);

}  // namespace lrnav
