// SPDX-License-Identifier: MIT
#include "core/decimate.h"

#include "core/frame_sizes.h"

namespace lrnav {

template <int W, int H>
Status decimate(const GreyView& src, DecimateMode mode, Frame<W, H>& out) {
  if (!src.valid() || src.width < W || src.height < H) return Errc::invalid_argument;
  if (mode == DecimateMode::pick) {
    for (int y = 0; y < H; ++y) {
      const int sy = static_cast<int>((2 * y + 1) * static_cast<int64_t>(src.height) / (2 * H));
      const uint8_t* srow = src.data + static_cast<ptrdiff_t>(sy) * src.stride;
      uint8_t* drow = out.row(y);
      for (int x = 0; x < W; ++x) {
        const int sx = static_cast<int>((2 * x + 1) * static_cast<int64_t>(src.width) / (2 * W));
        drow[x] = srow[static_cast<ptrdiff_t>(sx) * src.pixel_step];
      }
    }
    return {};
  }
  for (int y = 0; y < H; ++y) {
    const int y0 = static_cast<int>(static_cast<int64_t>(y) * src.height / H);
    const int y1 = static_cast<int>(static_cast<int64_t>(y + 1) * src.height / H);
    for (int x = 0; x < W; ++x) {
      const int x0 = static_cast<int>(static_cast<int64_t>(x) * src.width / W);
      const int x1 = static_cast<int>(static_cast<int64_t>(x + 1) * src.width / W);
      uint32_t sum = 0;
      for (int sy = y0; sy < y1; ++sy) {
        for (int sx = x0; sx < x1; ++sx) sum += src.at(sx, sy);
      }
      const uint32_t n = static_cast<uint32_t>((y1 - y0) * (x1 - x0));
      out.at(x, y) = static_cast<uint8_t>((sum + n / 2) / n);
    }
  }
  return {};
}

#define LRNAV_INSTANTIATE(W, H) template Status decimate<W, H>(const GreyView&, DecimateMode, Frame<W, H>&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
