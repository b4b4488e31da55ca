// SPDX-License-Identifier: MIT
// Heading measure 2: the axis of maximum left/right mutual information (section 3.2, eq. 3.1)
//   MI(a) = sum_{v,w} p(v,w; a) log2 [ p(v,w; a) / (pL(v; a) pR(w; a)) ]
//         = H(L) + H(R) - H(L,R),
// where the pairs are the pixels mirrored about the vertical axis at column a:
// (a - 1/2 - k, y) and (a + 1/2 + k, y) for a half-integer axis, (a - k, y) and (a + k, y)
// (k >= 1) for a whole-pixel axis, k < K = W/8 (4 at 32x24), every row. The axis is
// searched at half-pixel steps and refined by a parabola.
// kSymmetryBins = 8 contrast-normalised bins: the joint histogram has 64 cells for about 96
// pairs; 16 bins (256 cells) would leave most cells at 0 or 1 and make MI equal to the
// entropy of either side, whatever the symmetry.
#pragma once

#include <array>

#include "core/column_estimate.h"
#include "core/frame.h"
#include "core/frame_stats.h"
#include "core/quantise.h"

namespace lrnav {

inline constexpr int kSymmetryBins = kMiBins;

constexpr int symmetry_half_width(int w) { return w / 8 < 2 ? 2 : w / 8; }

// MI (bits) for every axis position j = 0 .. 2W - 2, axis column a = j / 2 (W-pixel
// coordinates). Axes too close to the border for K pairs get -1. Returns 2W - 1.
template <int W, int H>
int symmetry_profile(const Frame<W, H>& f, const FrameStats& st, std::array<float, 2 * W>& out);

template <int W, int H>
ColumnEstimate measure_symmetry(const Frame<W, H>& f, const FrameStats& st);

// The same from the frame's shared quantisation (quantise_mi; st: the frame's statistics).
template <int W, int H>
int symmetry_profile(const QuantisedFrame<W, H>& qf, std::array<float, 2 * W>& out);
template <int W, int H>
ColumnEstimate measure_symmetry(const QuantisedFrame<W, H>& qf, const FrameStats& st);

}  // namespace lrnav
