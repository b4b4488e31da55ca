// SPDX-License-Identifier: MIT
// The per-frame measure of the junction rotation (dissertation section 6.1, adapted): the
// entropy in bits of the gradient magnitude g = |I(x+1,y) - I(x,y)| + |I(x,y+1) - I(x,y)| over
// the central band of the frame above the floor (columns W*3/8 .. W*5/8, rows 0 .. 2H/3),
// in 16 bins of 4 grey levels (g >= 60 shares the last bin).
// Why not the grey-level entropy of the whole frame: on the render set a wall with doors at
// 1 m has as much grey-level entropy as a corridor opening, and the whole frame (56 degrees)
// sees the opening from far off its axis: that measure classifies 3 of the 15 sweeps with the
// default parameters and at most 8 with any parameters tried (docs/accuracy-junction.md).
// The gradient entropy of the band that looks along the heading is high only when the ceiling
// lights, wall edges and far end of an opening are in view. Section 6.2 also takes the entropy
// of the gradient magnitude image.
#pragma once

#include "core/frame.h"

namespace lrnav {

template <int W, int H>
float opening_entropy(const Frame<W, H>& f);

// The band, for tests and overlays: columns [x0, x1), rows [0, y1).
template <int W, int H>
struct OpeningBand {
  static constexpr int kX0 = (W * 3) / 8;
  static constexpr int kX1 = (W * 5 + 7) / 8;
  static constexpr int kY1 = (2 * H) / 3;
  static_assert(kX1 > kX0 && kX1 < W && kY1 >= 2 && kY1 < H, "band must leave room for forward differences");
};

}  // namespace lrnav
