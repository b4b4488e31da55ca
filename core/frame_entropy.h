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
#include "core/frame_stats.h"
#include "core/histogram.h"

namespace lrnav {

inline constexpr int kFrameBins = 32;
using FrameHistogram = Histogram<kFrameBins>;

namespace detail {
// Four interleaved partial histograms of precomputed bins, which break the store-to-load
// dependency of repeated bins (a corridor frame has long runs of equal grey levels), 16
// pixels an iteration: two instructions a pixel on x86-64.
template <size_t N>
constexpr FrameHistogram histogram_of_bins(const std::array<uint8_t, N>& bin) {
  static_assert(N <= 65535, "counts fit 16 bits");
  std::array<std::array<uint16_t, kFrameBins>, 4> part{};
  static_assert(N % 16 == 0, "frame sizes are multiples of 16 pixels");
  constexpr size_t kWhole = N - N % 32;
  for (size_t k = 0; k < kWhole; k += 32) {  // 32 pixels an iteration: less loop overhead
#pragma GCC unroll 8
    for (size_t l = 0; l < 32; l += 4) {
      ++part[0][bin[k + l]];
      ++part[1][bin[k + l + 1]];
      ++part[2][bin[k + l + 2]];
      ++part[3][bin[k + l + 3]];
    }
  }
  if constexpr (kWhole < N) {  // the last 16 (an 8x6 frame has 48 pixels)
#pragma GCC unroll 4
    for (size_t l = kWhole; l < N; l += 4) {
      ++part[0][bin[l]];
      ++part[1][bin[l + 1]];
      ++part[2][bin[l + 2]];
      ++part[3][bin[l + 3]];
    }
  }
  FrameHistogram h;
  for (size_t b = 0; b < static_cast<size_t>(kFrameBins); ++b)
    h.count[b] = static_cast<uint16_t>(part[0][b] + part[1][b] + part[2][b] + part[3][b]);
  h.total = static_cast<uint16_t>(N);
  return h;
}
}  // namespace detail

// The bins of all pixels first (one vectorised shift), then the partial histograms.
template <int W, int H>
constexpr FrameHistogram frame_histogram(const Frame<W, H>& f) {
  std::array<uint8_t, static_cast<size_t>(W * H)> bin;  // every entry written before it is read
  for (size_t k = 0; k < bin.size(); ++k) bin[k] = static_cast<uint8_t>(FrameHistogram::bin_of(f.px[k]));
  return detail::histogram_of_bins(bin);
}

// entropy_bits(h) of a frame's histogram: the same sums in the same order, without the
// table's range test per bin (a count never exceeds the frame's pixels, W * H <= kNLog2NMax).
template <int W, int H>
constexpr float frame_histogram_entropy_bits(const FrameHistogram& h) {
  static_assert(W * H <= kNLog2NMax, "every count of a frame histogram is in the n log2 n table");
  if (h.total == 0) return 0.0f;
  float s = 0.0f;
  for (uint16_t c : h.count) s += kNLog2N[c];
  const float e = log2_count(h.total) - s / static_cast<float>(h.total);
  return e > 0.0f ? e : 0.0f;
}

template <int W, int H>
constexpr float frame_entropy_bits(const Frame<W, H>& f) {
  return entropy_bits(frame_histogram(f));
}

// Frame statistics and histogram together, as the per-frame path needs both: one
// branch-free pass over 16-pixel blocks (GCC vector extensions: SSE2 / NEON byte min/max,
// 16-bit adds of the even and odd bytes, a shift and mask for the bins) gives min, max and
// sum lane by lane and every pixel's bin, then the histogram counts the bins. Same results
// as frame_stats() and frame_histogram().
template <int W, int H>
using FrameBins = std::array<uint8_t, static_cast<size_t>(W * H)>;

// The per-pixel pass of frame_stats_histogram() alone: the statistics and every pixel's bin.
template <int W, int H>
constexpr void frame_stats_bins(const Frame<W, H>& f, FrameStats& st, FrameBins<W, H>& bin);

// The histogram of the rows y0, y0 + step, ... of a frame's bins (four partial histograms,
// as histogram_of_bins).
template <int W, int H>
constexpr FrameHistogram histogram_of_rows(const FrameBins<W, H>& bin, int y0, int step) {
  static_assert(W % 4 == 0, "rows are counted four pixels at a time");
  std::array<std::array<uint16_t, kFrameBins>, 4> part{};
  int rows = 0;
  for (int y = y0; y < H; y += step, ++rows) {
    const uint8_t* b = bin.data() + y * W;
#pragma GCC unroll 8
    for (int x = 0; x < W; x += 4) {
      ++part[0][b[x]];
      ++part[1][b[x + 1]];
      ++part[2][b[x + 2]];
      ++part[3][b[x + 3]];
    }
  }
  FrameHistogram h;
  for (size_t b = 0; b < static_cast<size_t>(kFrameBins); ++b)
    h.count[b] = static_cast<uint16_t>(part[0][b] + part[1][b] + part[2][b] + part[3][b]);
  h.total = static_cast<uint16_t>(rows * W);
  return h;
}

// The histogram of the pixels of both (a frame's rows split in two sets).
constexpr FrameHistogram histogram_sum(const FrameHistogram& a, const FrameHistogram& b) {
  FrameHistogram h;
  for (size_t k = 0; k < static_cast<size_t>(kFrameBins); ++k)
    h.count[k] = static_cast<uint16_t>(a.count[k] + b.count[k]);
  h.total = static_cast<uint16_t>(a.total + b.total);
  return h;
}

template <int W, int H>
constexpr void frame_stats_histogram(const Frame<W, H>& f, FrameStats& st, FrameHistogram& h) {
  FrameBins<W, H> bin;  // every entry written before it is read
  frame_stats_bins(f, st, bin);
  h = detail::histogram_of_bins(bin);
}

template <int W, int H>
constexpr void frame_stats_bins(const Frame<W, H>& f, FrameStats& st, FrameBins<W, H>& bin) {
  using u8x16 = uint8_t __attribute__((vector_size(16)));
  using u16x8 = uint16_t __attribute__((vector_size(16)));
  constexpr size_t kLanes = 16;
  static_assert((W * H) % kLanes == 0, "frame sizes are multiples of 16 pixels");
  // The sum in 16-bit lanes, even and odd bytes apart: at most 64*48/16 * 255 = 48960 a lane.
  static_assert(W * H / kLanes * 255 <= 65535, "per-lane sums fit 16 bits");
  constexpr uint16_t kBinMask = static_cast<uint16_t>(((0xFF >> FrameHistogram::kShift) << 8) | (0xFF >> FrameHistogram::kShift));
  u8x16 lo = {}, hi = {};
  lo = lo - 1;  // 255
  u16x8 even = {}, odd = {};
#pragma GCC unroll 2
  for (size_t k = 0; k < f.px.size(); k += kLanes) {
    u8x16 v;
    __builtin_memcpy(&v, &f.px[k], sizeof v);
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
    const u16x8 w = reinterpret_cast<u16x8>(v);
    even += w & 0xFF;
    odd += w >> 8;
    // Every byte's bin v >> kShift: the 16-bit shift moves bits across the byte boundary,
    // which the mask clears.
    const u8x16 b = reinterpret_cast<u8x16>(static_cast<u16x8>((w >> FrameHistogram::kShift) & kBinMask));
    __builtin_memcpy(&bin[k], &b, sizeof b);
  }
  // Lane reductions by halving (byte min/max of the vector with its upper half moved down).
  lo = __builtin_shufflevector(lo, lo, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7) < lo
           ? __builtin_shufflevector(lo, lo, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7)
           : lo;
  hi = __builtin_shufflevector(hi, hi, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7) > hi
           ? __builtin_shufflevector(hi, hi, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7)
           : hi;
  uint32_t mn = 255, mx = 0, total = 0;
  for (size_t l = 0; l < kLanes / 2; ++l) {
    mn = lo[l] < mn ? lo[l] : mn;
    mx = hi[l] > mx ? hi[l] : mx;
  }
  for (size_t l = 0; l < kLanes / 2; ++l) total += static_cast<uint32_t>(even[l]) + static_cast<uint32_t>(odd[l]);
  st.min = static_cast<uint8_t>(mn);
  st.max = static_cast<uint8_t>(mx);
  st.mean = static_cast<float>(total) / static_cast<float>(W * H);
}

}  // namespace lrnav
