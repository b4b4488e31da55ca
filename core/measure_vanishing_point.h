// SPDX-License-Identifier: MIT
// Heading measure 4: vanishing point by self-similarity (section 3.4, after Kogan et al.).
// The frame I is halved (2x2 means) into D (W/2 x H/2). D is shifted across I, and at each
// offset o the mutual information between D and the window of I under it is computed
// (8 contrast-normalised bins, MI = H(D) + H(I_o) - H(D, I_o)). At the best offset the lines
// joining the corners of I and of the placed D meet at p = 2o (the centre of the zoom that
// maps I onto D); with pixel centres at integer coordinates D's pixel u covers I's pixels
// 2u and 2u+1, centre 2u + 1/2, which gives p = 2o - 1/2. Only p's column is kept.
// The offset is searched over all columns at the row the level camera's horizon predicts,
// then over the rows within +-kVpRowSlack of it at the best column offset and its two
// neighbours (coarse to fine: a third of the work of scoring every row at every column, and
// more accurate on the renders, docs/algorithms/heading.md); the column is refined by a
// parabola.
#pragma once

#include <array>

#include "core/column_estimate.h"
#include "core/frame.h"
#include "core/frame_stats.h"
#include "core/quantise.h"

namespace lrnav {

inline constexpr int kVpBins = kMiBins;
inline constexpr int kVpRowSlack = 1;

// MI (bits) for every column offset ox = 0 .. W/2: at the horizon's row, and the best of the
// rows within the slack for the best column offset of that row and its neighbours.
// Returns W/2 + 1.
template <int W, int H>
int vp_profile(const Frame<W, H>& f, const FrameStats& st, float horizon_row,
               std::array<float, W / 2 + 1>& out);

template <int W, int H>
ColumnEstimate measure_vanishing_point(const Frame<W, H>& f, const FrameStats& st, float horizon_row);

// The same with the frame's shared quantisation (quantise_mi of f).
template <int W, int H>
int vp_profile(const Frame<W, H>& f, const QuantisedFrame<W, H>& qf, const FrameStats& st, float horizon_row,
               std::array<float, W / 2 + 1>& out);
template <int W, int H>
ColumnEstimate measure_vanishing_point(const Frame<W, H>& f, const QuantisedFrame<W, H>& qf, const FrameStats& st,
                                       float horizon_row);

}  // namespace lrnav
