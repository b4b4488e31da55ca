// SPDX-License-Identifier: MIT
#include "core/opening_entropy.h"

#include "core/frame_sizes.h"
#include "core/histogram.h"

namespace lrnav {

template <int W, int H>
float opening_entropy(const Frame<W, H>& f) {
  using B = OpeningBand<W, H>;
  Histogram<16> h;
  for (int y = 0; y < B::kY1; ++y) {
    for (int x = B::kX0; x < B::kX1; ++x) {
      const int v = f.at(x, y);
      const int dx = f.at(x + 1, y) - v;
      const int dy = f.at(x, y + 1) - v;
      const int g = (dx < 0 ? -dx : dx) + (dy < 0 ? -dy : dy);
      h.add(static_cast<uint8_t>(g >= 64 ? 255 : 4 * g));
    }
  }
  return entropy_bits(h);
}

#define LRNAV_INSTANTIATE(W, H) template float opening_entropy<W, H>(const Frame<W, H>&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
