// SPDX-License-Identifier: MIT
// Jeffrey divergence of the grey-level histograms of two consecutive frames (section 4.2,
// eq. 4.2): J(p, q) = sum_v (p_v - q_v) log2(p_v / q_v), in bits, the symmetric form of the
// Kullback-Leibler divergence. The histograms are those of core/frame_entropy.h (32 bins)
// with one pseudo-count per bin (Laplace), so an empty bin never gives log(0):
//   p_v = (a_v + 1) / (N + B),  J = sum_v (a_v - b_v) (log2(a_v + 1) - log2(b_v + 1)) / (N + B).
// The logarithms come from the n*log2(n) table, never a log call. J grows as the robot nears
// the end (pixel velocities grow); g2 = beta2 - alpha2 J is the calibrated LinearModel.
#pragma once

#include "core/distance_measure.h"
#include "core/frame.h"
#include "core/frame_entropy.h"

namespace lrnav {

// J in bits from two histograms of the same total. Invalid when the totals differ or are 0.
DistanceMeasure jeffrey_divergence(const FrameHistogram& p, const FrameHistogram& q);

// value = J(prev, cur) in bits; invalid when either frame is black, saturated or uniform.
template <int W, int H>
DistanceMeasure measure_jeffrey(const Frame<W, H>& prev, const Frame<W, H>& cur);

}  // namespace lrnav
