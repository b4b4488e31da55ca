// SPDX-License-Identifier: MIT
#include "core/measure_entropy.h"

#include "core/frame_sizes.h"
#include "core/histogram.h"

namespace lrnav {

template <int W, int H>
int entropy_profile(const Frame<W, H>& f, const FrameStats& st, std::array<float, W>& out) {
  constexpr int kSlice = entropy_slice_width(W);
  constexpr int B = kEntropyBins;
  static_assert(kSlice < W);
  static_assert(H < 128, "per-column counts are int8 lanes");
  static_assert(W >= 8 && (W % 16 == 0 || W == 8), "sixteen pixels (one row, or two of width 8) at a time");
  // Per-column counts of the pixels at or above each bin's lower threshold
  // t_b = min + ceil(b range / B) (q(v) >= b <=> v >= t_b, see core/quantise.h), sixteen
  // pixels at a time: no division or histogram increment per pixel. Bin b of column x then
  // holds ge[b - 1][x] - ge[b][x] pixels. The unsigned v >= t is the signed
  // (v ^ 0x80) > ((t - 1) ^ 0x80), one compare on SSE2 and NEON.
  using s8x16 = int8_t __attribute__((vector_size(16)));
  using u8x16 = uint8_t __attribute__((vector_size(16)));
  using u16x8 = uint16_t __attribute__((vector_size(16)));
  constexpr int kVecs = W >= 16 ? W / 16 : 1;  // vectors per row (two rows per vector at W = 8)
  constexpr int kChunks = W * H / 16;
  const int lo = st.min;
  const int range = static_cast<int>(st.max) - lo + 1;
  s8x16 px[kChunks];
  for (int i = 0; i < kChunks; ++i) {
    u8x16 v;
    __builtin_memcpy(&v, f.px.data() + 16 * i, sizeof v);
    px[i] = reinterpret_cast<s8x16>(v ^ 0x80);
  }
  // cnt[b][x]: pixels of column x in bin b, uint16, padded so every slice loads as a run.
  constexpr int kPad = ((W + 7) / 8) * 8 + 8;
  std::array<std::array<uint16_t, kPad>, B> cnt{};
  s8x16 above[kVecs];  // pixels >= t_{b-1}; all of them for b = 0
  for (int j = 0; j < kVecs; ++j) above[j] = s8x16{} + static_cast<int8_t>(W >= 16 ? H : H / 2);
  for (int b = 0; b < B; ++b) {
    s8x16 ge[kVecs];
    for (int j = 0; j < kVecs; ++j) ge[j] = s8x16{};
    const int t = lo + ((b + 1) * range + B - 1) / B;  // t_{b+1}
    if (b + 1 < B && t <= 255) {
      const s8x16 tb = s8x16{} + static_cast<int8_t>((t - 1) ^ 0x80);
#pragma GCC unroll 8
      for (int i = 0; i < kChunks; i += kVecs) {
#pragma GCC unroll 4
        for (int j = 0; j < kVecs; ++j) ge[j] -= (px[i + j] > tb);  // +1 where v >= t
      }
    }
    for (int j = 0; j < kVecs; ++j) {
      const u8x16 c = reinterpret_cast<u8x16>(above[j] - ge[j]);
      const u8x16 z{};
      const u16x8 c0 = reinterpret_cast<u16x8>(
          __builtin_shufflevector(c, z, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23));
      const u16x8 c1 = reinterpret_cast<u16x8>(
          __builtin_shufflevector(c, z, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31));
      if constexpr (W == 8) {
        const u16x8 s = c0 + c1;  // the two rows of the vector: the same eight columns
        __builtin_memcpy(cnt[b].data(), &s, sizeof s);
      } else {
        __builtin_memcpy(cnt[b].data() + 16 * j, &c0, sizeof c0);
        __builtin_memcpy(cnt[b].data() + 16 * j + 8, &c1, sizeof c1);
      }
      above[j] = ge[j];
    }
  }
  // Slice histograms h[b][s] = sum of cnt[b][s .. s + kSlice), eight slices at a time.
  const int n = W - kSlice + 1;
  constexpr uint32_t kTotal = static_cast<uint32_t>(kSlice * H);
  static_assert(kTotal <= kNLog2NMax, "counts index the n log2 n table directly");
  std::array<std::array<uint16_t, kPad>, B> h;
  for (int b = 0; b < B; ++b)
    for (int s = 0; s < n; s += 8) {
      u16x8 acc{};
#pragma GCC unroll 8
      for (int k = 0; k < kSlice; ++k) {
        u16x8 v;
        __builtin_memcpy(&v, cnt[b].data() + s + k, sizeof v);
        acc += v;
      }
      __builtin_memcpy(h[b].data() + s, &acc, sizeof acc);
    }
  const float log2n = log2_count(kTotal), nf = static_cast<float>(kTotal);
  for (int s = 0; s < n; ++s) {
    float sum = 0.0f;
#pragma GCC unroll 16
    for (int b = 0; b < B; ++b) sum += kNLog2N[h[b][s]];
    const float e = log2n - sum / nf;  // entropy_bits: clamped at zero
    out[s] = e > 0.0f ? e : 0.0f;
  }
  return n;
}

template <int W, int H>
ColumnEstimate measure_entropy(const Frame<W, H>& f, const FrameStats& st) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  std::array<float, W> prof{};
  const int n = entropy_profile<W, H>(f, st, prof);
  int best = 0;
  float lo = prof[0];
  for (int i = 1; i < n; ++i) {
    if (prof[i] > prof[best]) best = i;
    if (prof[i] < lo) lo = prof[i];
  }
  const float peak = prof[best];
  if (peak <= 0.0f) return e;
  float off = 0.0f;
  if (best > 0 && best < n - 1) off = parabolic_offset(prof[best - 1], peak, prof[best + 1]);
  constexpr float kHalf = 0.5f * static_cast<float>(entropy_slice_width(W) - 1);
  e.col = to_col32<W>(static_cast<float>(best) + off + kHalf);
  // Confidence: how far the peak stands above the profile's floor, relative to the peak.
  e.confidence = (peak - lo) / peak;
  e.valid = e.confidence > 0.02f;
  return e;
}

#define LRNAV_INSTANTIATE(W, H)                                                                 \
  template int entropy_profile<W, H>(const Frame<W, H>&, const FrameStats&, std::array<float, W>&); \
  template ColumnEstimate measure_entropy<W, H>(const Frame<W, H>&, const FrameStats&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
