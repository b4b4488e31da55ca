// SPDX-License-Identifier: MIT
#include "core/measure_symmetry.h"

#include "core/frame_sizes.h"
#include "core/histogram.h"
#include "core/joint_histogram.h"
#include "core/quantise.h"

namespace lrnav {

template <int W, int H>
int symmetry_profile(const QuantisedFrame<W, H>& qf, std::array<float, 2 * W>& out) {
  constexpr int K = symmetry_half_width(W);
  constexpr int B = kSymmetryBins;
  static_assert(B == 8, "Joint8x8: 8 x 8 cells");
  constexpr int kPairs = K * H;
  using Joint = Joint8x8<joint_count_t<kPairs>>;
  static_assert(kPairs <= kNLog2NMax, "counts index the n log2 n table directly");
  // Axis j = l + r for the pair (l, r): even j = 2a (whole pixel), odd j (half pixel). Scored
  // axes of one parity, t = 0, 1, ...: whole a = K + t (t < W - 2K), half l0 = K - 1 + t
  // (t <= W - 2K). Pair k of axis t: left column K - 1 - k + t, right K + 1 + k + t (whole)
  // or K + k + t (half): for a fixed (k, row) both columns advance with t, so the cells of
  // one pair for sixteen axes are one vector OR of two shifted row loads.
  constexpr int kAxes = W - 2 * K + 1;  // of the half-pixel parity; one fewer whole-pixel
  constexpr int kVec = (kAxes + 15) / 16;
  constexpr int kLanes = 16 * kVec;
  static_assert(kAxes >= 1, "frame too narrow for K pairs");
  using u8x16 = uint8_t __attribute__((vector_size(16)));
  // The quantised frame q (the right pixel of a pair) and q * 8 (the left one); the 16-byte
  // loads of the last rows reach kLanes + 2K bytes past the frame, into the padding.
  static_assert(kLanes + 2 * K <= QuantisedFrame<W, H>::kPad, "loads stay inside the padding");
  const uint8_t* qr = qf.q.data();
  alignas(16) std::array<uint8_t, W * H + QuantisedFrame<W, H>::kPad> ql;
  for (int i = 0; i < static_cast<int>(ql.size()); i += 16) {
    u8x16 v;
    __builtin_memcpy(&v, qr + i, sizeof v);
    v <<= 3;
    __builtin_memcpy(ql.data() + i, &v, sizeof v);
  }
  // cell[k * H + y][t]: the joint cell (left level * 8 + right level) of pair k in row y.
  alignas(16) std::array<std::array<uint8_t, kLanes>, kPairs> cell;
  const int n = 2 * W - 1;
  // Axes too close to the border for K pairs: whole a < K or a > W - 1 - K, half
  // l0 < K - 1 or l0 > W - 1 - K.
  for (int j = 0; j < 2 * K - 1; ++j) out[j] = -1.0f;
  for (int j = 2 * (W - K); j < n; ++j) out[j] = -1.0f;
  const float log2n = log2_count(static_cast<uint32_t>(kPairs)), np = static_cast<float>(kPairs);
  // n log2 n sum of the histogram of the window of K columns starting at column c (< 0: not
  // yet known).
  std::array<float, W - K + 1> wsum;
  for (float& w : wsum) w = -1.0f;
  for (int parity = 0; parity < 2; ++parity) {
    const int axes = parity == 0 ? kAxes - 1 : kAxes;
    for (int k = 0; k < K; ++k) {
      const int lb = K - 1 - k, rb = parity == 0 ? K + 1 + k : K + k;
#pragma GCC unroll 8
      for (int y = 0; y < H; ++y) {
        const uint8_t* rowl = ql.data() + y * W;
        const uint8_t* rowr = qr + y * W;
#pragma GCC unroll 4
        for (int v = 0; v < kVec; ++v) {
          u8x16 l, r;
          __builtin_memcpy(&l, rowl + lb + 16 * v, sizeof l);
          __builtin_memcpy(&r, rowr + rb + 16 * v, sizeof r);
          const u8x16 c = l | r;
          __builtin_memcpy(cell[static_cast<size_t>(k * H + y)].data() + 16 * v, &c, sizeof c);
        }
      }
    }
    for (int t = 0; t < axes; ++t) {
      Joint joint{};
      const uint8_t* c = cell[0].data() + t;
#pragma GCC unroll 48
      for (int i = 0; i < kPairs; ++i) ++joint.c[c[i * kLanes]];
      // The marginals are the histograms of the K-column windows left and right of the axis;
      // a window is the left one of two axes and the right one of two others, so its
      // n log2 n sum is taken once (from whichever joint meets it first: the same counts,
      // summed in the same order).
      const int ls = t, rs = parity == 0 ? K + 1 + t : K + t;
      if (wsum[ls] < 0.0f) wsum[ls] = joint_rows_nlog2n(joint);
      if (wsum[rs] < 0.0f) wsum[rs] = joint_cols_nlog2n(joint);
      const float sl = wsum[ls], sr = wsum[rs];
      const float sj = joint_sum_nlog2n(joint);
      // H(L) + H(R) - H(L, R) with H = log2 N - (1 / N) sum n log2 n; each entropy clamped at
      // zero as entropy_bits does.
      const float hl = log2n - sl / np, hrr = log2n - sr / np, hj = log2n - sj / np;
      const float mi = (hl > 0.0f ? hl : 0.0f) + (hrr > 0.0f ? hrr : 0.0f) - (hj > 0.0f ? hj : 0.0f);
      const int j = parity == 0 ? 2 * (K + t) : 2 * (K - 1 + t) + 1;
      out[j] = mi > 0.0f ? mi : 0.0f;
    }
  }
  return n;
}

template <int W, int H>
ColumnEstimate measure_symmetry(const QuantisedFrame<W, H>& qf, const FrameStats& st) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  std::array<float, 2 * W> prof{};
  const int n = symmetry_profile<W, H>(qf, prof);
  int best = -1;
  float lo = 1e9f, sum = 0.0f;
  int cnt = 0;
  for (int j = 0; j < n; ++j) {
    if (prof[j] < 0.0f) continue;
    if (best < 0 || prof[j] > prof[best]) best = j;
    if (prof[j] < lo) lo = prof[j];
    sum += prof[j];
    ++cnt;
  }
  if (best < 0 || prof[best] <= 0.0f) return e;
  const float peak = prof[best];
  float off = 0.0f;
  if (best > 0 && best < n - 1 && prof[best - 1] >= 0.0f && prof[best + 1] >= 0.0f)
    off = parabolic_offset(prof[best - 1], peak, prof[best + 1]);
  e.col = to_col32<W>(0.5f * (static_cast<float>(best) + off));
  const float mean = sum / static_cast<float>(cnt);
  e.confidence = (peak - mean) / peak;
  e.valid = peak > 0.05f && e.confidence > 0.02f;
  return e;
}

template <int W, int H>
int symmetry_profile(const Frame<W, H>& f, const FrameStats& st, std::array<float, 2 * W>& out) {
  QuantisedFrame<W, H> qf;
  quantise_mi(f, st, qf);
  return symmetry_profile<W, H>(qf, out);
}

template <int W, int H>
ColumnEstimate measure_symmetry(const Frame<W, H>& f, const FrameStats& st) {
  if (!informative(st)) return {};
  QuantisedFrame<W, H> qf;
  quantise_mi(f, st, qf);
  return measure_symmetry<W, H>(qf, st);
}

#define LRNAV_INSTANTIATE(W, H)                                                                        \
  template int symmetry_profile<W, H>(const Frame<W, H>&, const FrameStats&, std::array<float, 2 * W>&); \
  template ColumnEstimate measure_symmetry<W, H>(const Frame<W, H>&, const FrameStats&);              \
  template int symmetry_profile<W, H>(const QuantisedFrame<W, H>&, std::array<float, 2 * W>&);        \
  template ColumnEstimate measure_symmetry<W, H>(const QuantisedFrame<W, H>&, const FrameStats&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
