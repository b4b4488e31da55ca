// SPDX-License-Identifier: MIT
// Entropy difference of two consecutive frames (section 4.3):
//   value = H(V; I_prev) - H(V; I_cur)  in bits,
// H the grey-level entropy of core/frame_entropy.h (32 bins, n*log2(n) table). The entropy
// changes faster as the robot nears the end of the corridor; the dissertation maps it to a
// distance by g3 = alpha3 / (H1 - H2). The filter takes a linear model of the raw difference
// (core/linear_model.h); docs/algorithms/distance.md discusses the choice.
#pragma once

#include "core/distance_measure.h"
#include "core/frame.h"

namespace lrnav {

// From two entropies already computed (the gate computes the current frame's entropy).
DistanceMeasure entropy_difference(float h_prev_bits, float h_cur_bits);

// value = H(prev) - H(cur) in bits; invalid when either frame is black, saturated or uniform.
template <int W, int H>
DistanceMeasure measure_entropy_diff(const Frame<W, H>& prev, const Frame<W, H>& cur);

}  // namespace lrnav
