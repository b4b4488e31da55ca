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

// Four interleaved partial histograms break the store-to-load dependency of repeated bins
// (a corridor frame has long runs of equal grey levels); about 3x faster than one.
template <int W, int H>
constexpr FrameHistogram frame_histogram(const Frame<W, H>& f) {
  static_assert((W * H) % 4 == 0, "frame sizes are multiples of 4 pixels");
  std::array<std::array<uint16_t, kFrameBins>, 4> part{};
  for (size_t k = 0; k < f.px.size(); k += 4) {
    ++part[0][FrameHistogram::bin_of(f.px[k])];
    ++part[1][FrameHistogram::bin_of(f.px[k + 1])];
    ++part[2][FrameHistogram::bin_of(f.px[k + 2])];
    ++part[3][FrameHistogram::bin_of(f.px[k + 3])];
  }
  FrameHistogram h;
  for (size_t b = 0; b < static_cast<size_t>(kFrameBins); ++b)
    h.count[b] = static_cast<uint16_t>(part[0][b] + part[1][b] + part[2][b] + part[3][b]);
  h.total = static_cast<uint16_t>(W * H);
  return h;
}

template <int W, int H>
constexpr float frame_entropy_bits(const Frame<W, H>& f) {
  return entropy_bits(frame_histogram(f));
}

}  // namespace lrnav
