// SPDX-License-Identifier: MIT
#include "core/decimate.h"

#include <array>
#include <cstddef>

#include "core/frame_sizes.h"
#include "core/simd4.h"

namespace lrnav {

namespace {

// Overlap of [a0, a1) and [b0, b1).
constexpr int64_t overlap(int64_t a0, int64_t a1, int64_t b0, int64_t b1) {
  const int64_t lo = a0 > b0 ? a0 : b0, hi = a1 < b1 ? a1 : b1;
  return hi > lo ? hi - lo : 0;
}

// Exact area weights in integers: along x, output column x covers [x w, (x+1) w) and source
// column s covers [s W, (s+1) W) in units of 1/W source pixel; the weight of s is their
// overlap (0..W, summing to w). Likewise along y in units of 1/H. Rounded mean of
// sum wy wx p over the footprint's total weight w h. src.width <= 4096 (caller).
template <int W, int H>
void decimate_area_fractional(const GreyView& src, Frame<W, H>& out) {
  const int64_t w = src.width, h = src.height;
  std::array<uint32_t, 4096> col{};  // row-weighted column sums, at most 255 h
  for (int y = 0; y < H; ++y) {
    const int64_t ya = y * h, yb = (y + 1) * h;
    const int sy0 = static_cast<int>(ya / H), sy1 = static_cast<int>((yb + H - 1) / H);
    for (int64_t sx = 0; sx < w; ++sx) col[static_cast<size_t>(sx)] = 0;
    for (int sy = sy0; sy < sy1 && sy < src.height; ++sy) {
      const uint32_t wy = static_cast<uint32_t>(overlap(ya, yb, int64_t{sy} * H, int64_t{sy + 1} * H));
      if (wy == 0) continue;
      for (int sx = 0; sx < src.width; ++sx) col[static_cast<size_t>(sx)] += wy * src.at(sx, sy);
    }
    uint8_t* drow = out.row(y);
    const uint64_t total = static_cast<uint64_t>(w) * static_cast<uint64_t>(h);
    for (int x = 0; x < W; ++x) {
      const int64_t xa = x * w, xe = (x + 1) * w;
      const int sx0 = static_cast<int>(xa / W), sx1 = static_cast<int>((xe + W - 1) / W);
      uint64_t sum = 0;
      for (int sx = sx0; sx < sx1 && sx < src.width; ++sx) {
        const uint64_t wx = static_cast<uint64_t>(overlap(xa, xe, int64_t{sx} * W, int64_t{sx + 1} * W));
        sum += wx * col[static_cast<size_t>(sx)];
      }
      drow[x] = static_cast<uint8_t>((sum + total / 2) / total);
    }
  }
}

// Whole footprints of KX x ky pixels (src.width = KX W, src.height = ky H, KX ky <= 257 so
// every sum fits in 16 bits; pixel_step 1): for each output row, the ky source rows are
// summed column by column in registers, sixteen columns a step (uint8 -> uint16 widening
// adds: SSE2 / NEON), then each output pixel adds its KX column sums (a fixed, unrolled
// count) and takes the rounded mean (sum + n/2) / n by a multiplication, q = ((sum + n/2) m)
// >> 32 with m = ceil(2^32 / n): exact while (sum + n/2)(m n - 2^32) < 2^32, which holds for
// n < 4096 and sums below 2^16. The same results as the general loop below.
template <int KX, int W, int H>
void decimate_area_whole(const GreyView& src, Frame<W, H>& out) {
  using namespace simd;
  static_assert(KX * W <= 4096);
  constexpr int kW = KX * W;
  const int ky = src.height / H;
  const uint32_t n = static_cast<uint32_t>(KX * ky);
  const uint64_t m = ((uint64_t{1} << 32) + n - 1) / n;
  const uint32_t half = n / 2;
  uint16_t col[kW + 16];
  const u8x16 z8{};
  for (int y = 0; y < H; ++y) {
    const uint8_t* r0 = src.data + static_cast<ptrdiff_t>(y) * ky * src.stride;
    int sx = 0;
    for (; sx + 16 <= kW; sx += 16) {
      u16x8 lo{}, hi{};
      const uint8_t* p = r0 + sx;
      for (int r = 0; r < ky; ++r, p += src.stride) {
        u8x16 v;
        __builtin_memcpy(&v, p, sizeof v);
        lo += reinterpret_cast<u16x8>(
            __builtin_shufflevector(v, z8, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23));
        hi += reinterpret_cast<u16x8>(
            __builtin_shufflevector(v, z8, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31));
      }
      __builtin_memcpy(col + sx, &lo, sizeof lo);
      __builtin_memcpy(col + sx + 8, &hi, sizeof hi);
    }
    for (; sx < kW; ++sx) {
      uint32_t s = 0;
      for (int r = 0; r < ky; ++r) s += r0[static_cast<ptrdiff_t>(r) * src.stride + sx];
      col[sx] = static_cast<uint16_t>(s);
    }
    uint8_t* drow = out.row(y);
    for (int x = 0; x < W; ++x) {
      uint32_t s = half;
      for (int j = 0; j < KX; ++j) s += col[x * KX + j];
      drow[x] = static_cast<uint8_t>((s * m) >> 32);
    }
  }
}

}  // namespace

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
  constexpr int kMaxAreaWidth = 4096;
  // Whole footprints of the common factors (a 160x120 render -> 32x24: 5 x 5).
  if (src.pixel_step == 1 && src.height % H == 0 &&
      src.height / H * (src.width / W) <= 257 && src.width % W == 0) {
    switch (src.width / W) {
      case 2: decimate_area_whole<2>(src, out); return {};
      case 4: decimate_area_whole<4>(src, out); return {};
      case 5: decimate_area_whole<5>(src, out); return {};
      case 10: decimate_area_whole<10>(src, out); return {};
      default: break;
    }
  }
  if (mode == DecimateMode::area_exact && (src.width % W != 0 || src.height % H != 0) &&
      src.width <= kMaxAreaWidth) {
    decimate_area_fractional(src, out);
    return {};
  }
  // Area: column bounds computed once. Each output row first sums its source rows column by
  // column (sequential, vectorisable), then sums each footprint's columns: about 4x faster
  // than summing footprint by footprint. Sources wider than kMaxAreaWidth (or footprints
  // taller than 257 rows, which could overflow the 16-bit column sums) take the plain loop.
  std::array<int, W + 1> xb{};
  for (int x = 0; x <= W; ++x) xb[static_cast<size_t>(x)] = static_cast<int>(static_cast<int64_t>(x) * src.width / W);
  const ptrdiff_t step = src.pixel_step;
  const bool fast = src.width <= kMaxAreaWidth && (src.height + H - 1) / H <= 257;
  // Column sums in blocks of kBlock pixels: a loop of known trip count, which GCC vectorises
  // at -O2 (SSE2 / NEON widening adds), then a scalar tail.
  constexpr size_t kBlock = 16;
  std::array<uint16_t, kMaxAreaWidth> col;
  // The rounded mean (sum + n/2) / n as a multiplication: q = ((sum + n/2) * m) >> 32 with
  // m = ceil(2^32 / n) is exact while (sum + n/2) * (m n - 2^32) < 2^32, i.e. for every
  // footprint of n < 4096 pixels of at most 255 (larger ones divide). m per output column,
  // recomputed only when the footprint height changes.
  std::array<uint64_t, W> recip{};
  std::array<uint32_t, W> npx{};
  int recip_rows = -1;
  for (int y = 0; y < H; ++y) {
    const int y0 = static_cast<int>(static_cast<int64_t>(y) * src.height / H);
    const int y1 = static_cast<int>(static_cast<int64_t>(y + 1) * src.height / H);
    uint8_t* drow = out.row(y);
    if (fast) {
      const size_t w = static_cast<size_t>(src.width);
      for (size_t sx = 0; sx < w; ++sx) col[sx] = 0;
      for (int sy = y0; sy < y1; ++sy) {
        const uint8_t* srow = src.data + static_cast<ptrdiff_t>(sy) * src.stride;
        if (step == 1) {
          size_t sx = 0;
          for (; sx + kBlock <= w; sx += kBlock) {
            for (size_t l = 0; l < kBlock; ++l) col[sx + l] = static_cast<uint16_t>(col[sx + l] + srow[sx + l]);
          }
          for (; sx < w; ++sx) col[sx] = static_cast<uint16_t>(col[sx] + srow[sx]);
        } else {
          for (size_t sx = 0; sx < w; ++sx) col[sx] = static_cast<uint16_t>(col[sx] + srow[static_cast<ptrdiff_t>(sx) * step]);
        }
      }
      if (y1 - y0 != recip_rows) {
        recip_rows = y1 - y0;
        for (size_t x = 0; x < static_cast<size_t>(W); ++x) {
          const uint32_t n = static_cast<uint32_t>(recip_rows * (xb[x + 1] - xb[x]));
          npx[x] = n;
          recip[x] = n < 4096 ? ((uint64_t{1} << 32) + n - 1) / n : 0;
        }
      }
      for (int x = 0; x < W; ++x) {
        const size_t u = static_cast<size_t>(x);
        uint32_t sum = 0;
        for (int sx = xb[u]; sx < xb[u + 1]; ++sx) sum += col[static_cast<size_t>(sx)];
        const uint32_t n = npx[u];
        const uint32_t q = recip[u] != 0 ? static_cast<uint32_t>(((sum + n / 2) * recip[u]) >> 32) : (sum + n / 2) / n;
        drow[x] = static_cast<uint8_t>(q);
      }
      continue;
    }
    for (int x = 0; x < W; ++x) {
      const int x0 = xb[static_cast<size_t>(x)];
      const int x1 = xb[static_cast<size_t>(x) + 1];
      uint32_t sum = 0;
      for (int sy = y0; sy < y1; ++sy) {
        for (int sx = x0; sx < x1; ++sx) sum += src.at(sx, sy);
      }
      const uint32_t n = static_cast<uint32_t>((y1 - y0) * (x1 - x0));
      drow[x] = static_cast<uint8_t>((sum + n / 2) / n);
    }
  }
  return {};
}

#define LRNAV_INSTANTIATE(W, H) template Status decimate<W, H>(const GreyView&, DecimateMode, Frame<W, H>&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
