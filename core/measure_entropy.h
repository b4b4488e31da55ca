// SPDX-License-Identifier: MIT
// Heading measure 1: the column of maximum grey-level entropy (dissertation section 3.1).
//   H(x) = -sum_v p(v; x) log2 p(v; x),  p(.; x) the histogram of the vertical slice of
//   width w centred at x;  column = argmax_x H(x), refined to sub-pixel by a parabola.
// Histograms: kEntropyBins contrast-normalised bins (frame_stats.h). 8 bins: a 32x24 slice
// 4 pixels wide holds 96 pixels, 12 samples per bin on average; 256 bins would give every
// pixel its own bin and a flat entropy of about log2(96) everywhere. Until 2026-12-13 it was
// 16 bins (6 samples a bin); 8 halve the measure's threshold compares and n log2 n look-ups
// (0.46 -> 0.27 us) and on the render sets the measure is no worse for it (pinhole MAE drives
// 19.8 -> 18.9 deg, hard sets 17.9 -> 17.5, sweeps 14.7 -> 14.8; docs/performance.md).
#pragma once

#include <array>

#include "core/column_estimate.h"
#include "core/frame.h"
#include "core/frame_stats.h"

namespace lrnav {

inline constexpr int kEntropyBins = 8;

// Slice width in pixels of a W-wide frame: W/8 (4 at 32x24), at least 2.
constexpr int entropy_slice_width(int w) { return w / 8 < 2 ? 2 : w / 8; }

// Entropy (bits) of every slice position s = 0 .. W - w; slice s covers columns
// [s, s + w) and is centred at s + (w - 1) / 2. Returns the number of positions.
template <int W, int H>
int entropy_profile(const Frame<W, H>& f, const FrameStats& st, std::array<float, W>& out);

template <int W, int H>
ColumnEstimate measure_entropy(const Frame<W, H>& f, const FrameStats& st);

}  // namespace lrnav
