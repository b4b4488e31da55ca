// SPDX-License-Identifier: MIT
// Contrast-normalised quantisation of a whole frame into Bins levels, exactly
// Quantiser<Bins> of core/frame_stats.h (q = (v - min) * Bins / range, range = max - min + 1),
// without a division per pixel: q(v) >= b  <=>  v - min >= ceil(b * range / Bins), so q is the
// number of the Bins - 1 thresholds t_b = min + ceil(b * range / Bins) that v reaches. Sixteen
// pixels at a time with GCC vector extensions (SSE2 / NEON).
#pragma once

#include <array>
#include <cstdint>

#include "core/frame.h"
#include "core/frame_stats.h"

namespace lrnav {

using qu8x16 = uint8_t __attribute__((vector_size(16)));

// Quantiser<Bins> of sixteen grey levels at a time. The unsigned v >= t is the signed
// (v ^ 0x80) > ((t - 1) ^ 0x80): one compare on SSE2 and NEON.
template <int Bins>
struct VecQuantiser {
  static_assert(Bins >= 2 && Bins <= 64);
  using s8x16 = int8_t __attribute__((vector_size(16)));
  s8x16 thr[Bins - 1];
  int nthr = 0;
  explicit VecQuantiser(const FrameStats& st) {
    const int lo = st.min;
    const int range = static_cast<int>(st.max) - lo + 1;
    for (int b = 1; b < Bins; ++b) {
      const int t = lo + (b * range + Bins - 1) / Bins;  // >= lo + 1 >= 1
      if (t > 255) break;  // no level reaches it (only when range covers few levels per bin)
      thr[nthr++] = s8x16{} + static_cast<int8_t>((t - 1) ^ 0x80);
    }
  }
  // All Bins - 1 thresholds are reachable (every frame whose range is >= Bins levels):
  // a fixed, unrolled sequence of compares.
  bool full() const { return nthr == Bins - 1; }
  qu8x16 apply_full(qu8x16 v) const {
    const s8x16 sv = reinterpret_cast<s8x16>(v ^ 0x80);
    s8x16 q{};
#pragma GCC unroll 64
    for (int k = 0; k < Bins - 1; ++k) q -= (sv > thr[k]);  // +1 where v >= t
    return reinterpret_cast<qu8x16>(q);
  }
  qu8x16 operator()(qu8x16 v) const {
    if (full()) return apply_full(v);
    const s8x16 sv = reinterpret_cast<s8x16>(v ^ 0x80);
    s8x16 q{};
    for (int k = 0; k < nthr; ++k) q -= (sv > thr[k]);
    return reinterpret_cast<qu8x16>(q);
  }
};

// out[i] = Quantiser<Bins>(st)(f.px[i]) << shift, for every pixel.
template <int Bins, int W, int H>
void quantise_frame(const Frame<W, H>& f, const FrameStats& st, uint8_t* out, int shift = 0) {
  static_assert((W * H) % 16 == 0, "sixteen pixels at a time");
  const VecQuantiser<Bins> vq(st);
  auto run = [&](auto&& qf) {
    for (int i = 0; i < W * H; i += 16) {
      qu8x16 v;
      __builtin_memcpy(&v, f.px.data() + i, sizeof v);
      qu8x16 r = qf(v);
      if (shift != 0) r = r << shift;
      __builtin_memcpy(out + i, &r, sizeof r);
    }
  };
  if (vq.full()) run([&](qu8x16 v) { return vq.apply_full(v); });
  else run([&](qu8x16 v) { return vq(v); });
}

// The frame's levels in the 8 contrast-normalised bins of the mutual-information measures,
// made once per frame and shared by the symmetry (section 3.2) and the self-similarity
// (section 3.4) measures. Zero-padded by 2W + 16 bytes, so the measures' 16-byte loads that
// start in the last row stay inside (they never use the padding's values).
inline constexpr int kMiBins = 8;

template <int W, int H>
struct QuantisedFrame {
  static constexpr int kPad = 2 * W + 16;
  alignas(16) std::array<uint8_t, static_cast<size_t>(W * H + kPad)> q;
  const uint8_t* row(int y) const { return q.data() + y * W; }
};

template <int W, int H>
void quantise_mi(const Frame<W, H>& f, const FrameStats& st, QuantisedFrame<W, H>& out) {
  quantise_frame<kMiBins>(f, st, out.q.data());
  for (int i = W * H; i < W * H + QuantisedFrame<W, H>::kPad; ++i) out.q[static_cast<size_t>(i)] = 0;
}

}  // namespace lrnav
