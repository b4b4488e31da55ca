// SPDX-License-Identifier: MIT
#include "core/measure_vanishing_point.h"

#include <cmath>

#include "core/frame_sizes.h"
#include "core/histogram.h"
#include "core/joint_histogram.h"
#include "core/quantise.h"

namespace lrnav {

template <int W, int H>
int vp_profile(const Frame<W, H>& f, const QuantisedFrame<W, H>& qf, const FrameStats& st, float horizon_row,
               std::array<float, W / 2 + 1>& out) {
  constexpr int DW = W / 2, DH = H / 2, B = kVpBins;
  static_assert(B == 8, "Joint8x8: 8 x 8 cells");
  constexpr int kN = DW * DH;
  static_assert(kN <= kNLog2NMax, "counts index the n log2 n table directly");
  using Joint = Joint8x8<joint_count_t<kN>>;
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "pixel pairs as uint16 lanes");
  using u8x16 = uint8_t __attribute__((vector_size(16)));
  // Rows of D in whole vectors of sixteen (DW = 16 at 32x24; 4 and 8 at the small sizes).
  constexpr int kRowVec = (DW + 15) / 16;
  constexpr int kRowLanes = 16 * kRowVec;
  const VecQuantiser<B> vq(st);
  // The window's 16-byte loads reach kRowLanes - DW bytes past its last row.
  static_assert(kRowLanes <= QuantisedFrame<W, H>::kPad, "loads stay inside the padding");
  const uint8_t* qi = qf.q.data();
  // D's levels pre-multiplied by 8, one padded row of kRowLanes per row of D: a sample's
  // joint cell is qd8 | qi, sixteen samples at a time. D = (a + b + c + d + 2) / 4 of each
  // 2x2 block, quantised like the frame (its values lie in the frame's [min, max]).
  alignas(16) std::array<uint8_t, kRowLanes * DH> qd8{};
  if constexpr (DW % 16 == 0) {
    using u16x8 = uint16_t __attribute__((vector_size(16)));
    for (int v = 0; v < DH; ++v) {
      for (int u = 0; u < DW; u += 16) {
        // Thirty-two pixels of each row: the byte pairs (2u', 2u' + 1) are the uint16 lanes.
        u16x8 a[2], b[2];
        __builtin_memcpy(a, f.row(2 * v) + 2 * u, sizeof a);
        __builtin_memcpy(b, f.row(2 * v + 1) + 2 * u, sizeof b);
        u16x8 m[2];
        for (int h = 0; h < 2; ++h)
          m[h] = ((a[h] & 0xff) + (a[h] >> 8) + (b[h] & 0xff) + (b[h] >> 8) + 2) >> 2;
        const u8x16 d = __builtin_shufflevector(reinterpret_cast<u8x16>(m[0]), reinterpret_cast<u8x16>(m[1]),
                                                0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
        const u8x16 qd = vq(d) << 3;
        __builtin_memcpy(qd8.data() + v * kRowLanes + u, &qd, sizeof qd);
      }
    }
  } else {
    const Quantiser<B> q(st);
    for (int v = 0; v < DH; ++v) {
      const uint8_t* r0 = f.row(2 * v);
      const uint8_t* r1 = f.row(2 * v + 1);
      for (int u = 0; u < DW; ++u) {
        const int s = r0[2 * u] + r0[2 * u + 1] + r1[2 * u] + r1[2 * u + 1];
        qd8[static_cast<size_t>(v * kRowLanes + u)] = static_cast<uint8_t>(q(static_cast<uint8_t>((s + 2) / 4)) << 3);
      }
    }
  }
  // Row offset predicted by the horizon: p_y = 2 oy - 1/2.
  int oy_mid = static_cast<int>(std::lround((horizon_row + 0.5f) * 0.5f));
  int oy0 = oy_mid - kVpRowSlack, oy1 = oy_mid + kVpRowSlack;
  if (oy0 < 0) oy0 = 0;
  if (oy1 > H - DH) oy1 = H - DH;
  if (oy0 > oy1) oy0 = oy1;
  const float log2n = log2_count(static_cast<uint32_t>(kN)), nf = static_cast<float>(kN);
  // H(D): every offset pairs all of D's pixels, so the joint's row marginal is D's histogram
  // (entropy_bits of it, from the first offset scored).
  float h_d = -1.0f;
  auto mi_at = [&](int ox, int oy) {
    alignas(16) std::array<uint8_t, kRowLanes * DH> cell;
    for (int v = 0; v < DH; ++v) {
      const uint8_t* ir = qi + (oy + v) * W + ox;
#pragma GCC unroll 4
      for (int k = 0; k < kRowVec; ++k) {
        u8x16 a, b;
        __builtin_memcpy(&a, qd8.data() + v * kRowLanes + 16 * k, sizeof a);
        __builtin_memcpy(&b, ir + 16 * k, sizeof b);
        const u8x16 c = a | b;
        __builtin_memcpy(cell.data() + v * kRowLanes + 16 * k, &c, sizeof c);
      }
    }
    Joint joint{};
#pragma GCC unroll 16
    for (int v = 0; v < DH; ++v) {
      const uint8_t* c = cell.data() + v * kRowLanes;
#pragma GCC unroll 16
      for (int u = 0; u < DW; ++u) ++joint.c[c[u]];
    }
    if (h_d < 0.0f) {
      const float hd = log2n - joint_rows_nlog2n(joint) / nf;
      h_d = hd > 0.0f ? hd : 0.0f;
    }
    const float sw = joint_cols_nlog2n(joint);
    const float sj = joint_sum_nlog2n(joint);
    // entropy_bits of each table (clamped at zero), as before.
    const float h_w = log2n - sw / nf, h_j = log2n - sj / nf;
    return h_d + (h_w > 0.0f ? h_w : 0.0f) - (h_j > 0.0f ? h_j : 0.0f);
  };
  // Coarse to fine in the row: every column offset at the row the horizon predicts, then
  // the other rows of the slack only around the best column offset (and its neighbours,
  // which the parabola uses).
  int oy_c = oy_mid < oy0 ? oy0 : oy_mid > oy1 ? oy1 : oy_mid;
  int bx = 0;
  for (int ox = 0; ox <= W - DW; ++ox) {
    const float mi = mi_at(ox, oy_c);
    out[ox] = mi > 0.0f ? mi : 0.0f;
    if (out[ox] > out[bx]) bx = ox;
  }
  for (int ox = bx - 1; ox <= bx + 1; ++ox) {
    if (ox < 0 || ox > W - DW) continue;
    for (int oy = oy0; oy <= oy1; ++oy) {
      if (oy == oy_c) continue;
      const float mi = mi_at(ox, oy);
      if (mi > out[ox]) out[ox] = mi;
    }
  }
  return W - DW + 1;
}

template <int W, int H>
ColumnEstimate measure_vanishing_point(const Frame<W, H>& f, const QuantisedFrame<W, H>& qf, const FrameStats& st,
                                       float horizon_row) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  std::array<float, W / 2 + 1> prof{};
  const int n = vp_profile<W, H>(f, qf, st, horizon_row, prof);
  int best = 0;
  float sum = 0.0f;
  for (int i = 0; i < n; ++i) {
    if (prof[i] > prof[best]) best = i;
    sum += prof[i];
  }
  const float peak = prof[best];
  if (peak <= 0.0f) return e;
  float off = 0.0f;
  if (best > 0 && best < n - 1) off = parabolic_offset(prof[best - 1], peak, prof[best + 1]);
  e.col = to_col32<W>(2.0f * (static_cast<float>(best) + off) - 0.5f);
  const float mean = sum / static_cast<float>(n);
  e.confidence = (peak - mean) / peak;
  e.valid = peak > 0.05f && e.confidence > 0.02f;
  return e;
}

template <int W, int H>
int vp_profile(const Frame<W, H>& f, const FrameStats& st, float horizon_row, std::array<float, W / 2 + 1>& out) {
  QuantisedFrame<W, H> qf;
  quantise_mi(f, st, qf);
  return vp_profile<W, H>(f, qf, st, horizon_row, out);
}

template <int W, int H>
ColumnEstimate measure_vanishing_point(const Frame<W, H>& f, const FrameStats& st, float horizon_row) {
  if (!informative(st)) return {};
  QuantisedFrame<W, H> qf;
  quantise_mi(f, st, qf);
  return measure_vanishing_point<W, H>(f, qf, st, horizon_row);
}

#define LRNAV_INSTANTIATE(W, H)                                                                    \
  template int vp_profile<W, H>(const Frame<W, H>&, const FrameStats&, float,                      \
                                std::array<float, W / 2 + 1>&);                                    \
  template ColumnEstimate measure_vanishing_point<W, H>(const Frame<W, H>&, const FrameStats&, float);     \
  template int vp_profile<W, H>(const Frame<W, H>&, const QuantisedFrame<W, H>&, const FrameStats&, float, \
                                std::array<float, W / 2 + 1>&);                                    \
  template ColumnEstimate measure_vanishing_point<W, H>(const Frame<W, H>&, const QuantisedFrame<W, H>&,   \
                                                        const FrameStats&, float);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
