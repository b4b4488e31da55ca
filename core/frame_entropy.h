// SPDX-License-Identifier: MIT
// Grey-level histogram and entropy of a whole frame, H(V; I) of sections 4.3 and 8.4, shared
// by the entropy-difference and Jeffrey-divergence distance measures and by the
// rapid-perception gate. Fixed bins on the raw grey level (no contrast normalisation: a
// change of exposure is a change of the image, which is what these measures look for).
// kFrameBins = 32 levels of 8 grey values: a 32x24 frame has 768 pixels, 24 per bin on
// average, so the histogram is not dominated by empty bins and by the render's sensor noise
// (sigma = 2.5 grey levels); see docs/algorithms/distance.md for the choice.
#pragma once

#include "core/frame.h"
#include "core/histogram.h"

namespace lrnav {

inline constexpr int kFrameBins = 32;
using FrameHistogram = Histogram<kFrameBins>;

template <int W, int H>
constexpr FrameHistogram frame_histogram(const Frame<W, H>& f) {
  FrameHistogram h;
  for (uint8_t v : f.px) ++h.count[FrameHistogram::bin_of(v)];
  h.total = static_cast<uint16_t>(W * H);
  return h;
}

template <int W, int H>
constexpr float frame_entropy_bits(const Frame<W, H>& f) {
  return entropy_bits(frame_histogram(f));
}

}  // namespace lrnav
