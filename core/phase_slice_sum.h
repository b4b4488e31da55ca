// SPDX-License-Identifier: MIT
// The aggregate phase of section 3.3 as the dissertation writes it, for comparison with the
// refined heading measure 3 (core/measure_phase.h) in `lrnav bench` and tests/bench: the
// Sobel gradient's phase phi(x, y) at every interior pixel, summed over the vertical slice
// C(x) of w = entropy_slice_width(W) columns about x (the slices of section 3.1),
//   AP(x) = sum_{(x', y) in C(x)} phi(x', y),   column = argmin_x |AP(x)|,
// where "the phase angles of the left and right sides balance each other, yielding a small
// sum". phi is read as the gradient's angle from the vertical folded to (-pi/2, pi/2],
// phi = atan(gx / gy) (pi/2 for gy = 0, 0 for a zero gradient), so that the mirror image of
// an edge has the opposite phase and a mirror-symmetric frame sums to zero about its axis;
// atan2's full circle would give pi - phi instead. atan by a polynomial (error < 1e-5 rad),
// four lanes at a time. Not on the per-frame path (docs/algorithms/heading.md says why the
// slice sum was replaced); confidence: 1 - |AP(best)| / mean |AP|.
#pragma once

#include <array>

#include "core/column_estimate.h"
#include "core/frame.h"
#include "core/frame_stats.h"

namespace lrnav {

// AP at every slice position s = 0 .. W - w (slice s covers columns s .. s + w - 1, centre
// s + (w - 1) / 2). Returns W - w + 1.
template <int W, int H>
int phase_slice_profile(const Frame<W, H>& f, std::array<float, W>& out);

template <int W, int H>
ColumnEstimate measure_phase_slice_sum(const Frame<W, H>& f, const FrameStats& st);

}  // namespace lrnav
