// SPDX-License-Identifier: MIT
#include "core/measure_vanishing_point.h"

#include "core/frame_sizes.h"
#include "core/histogram.h"

namespace lrnav {

template <int W, int H>
int vp_profile(const Frame<W, H>& f, const FrameStats& st, float horizon_row,
               std::array<float, W / 2 + 1>& out) {
  constexpr int DW = W / 2, DH = H / 2, B = kVpBins;
  constexpr uint32_t kN = static_cast<uint32_t>(DW * DH);
  const Quantiser<B> q(st);
  std::array<uint8_t, W * H> qi{};
  for (int i = 0; i < W * H; ++i) qi[i] = q(f.px[i]);
  std::array<uint8_t, DW * DH> qd{};
  std::array<uint16_t, B> hd{};
  for (int v = 0; v < DH; ++v) {
    for (int u = 0; u < DW; ++u) {
      const int s = f.at(2 * u, 2 * v) + f.at(2 * u + 1, 2 * v) + f.at(2 * u, 2 * v + 1) +
                    f.at(2 * u + 1, 2 * v + 1);
      const uint8_t m = q(static_cast<uint8_t>((s + 2) / 4));
      qd[v * DW + u] = m;
      ++hd[m];
    }
  }
  const float h_d = entropy_bits(hd, kN);
  // Row offset predicted by the horizon: p_y = 2 oy - 1/2.
  int oy_mid = static_cast<int>((horizon_row + 0.5f) * 0.5f + 0.5f);
  int oy0 = oy_mid - kVpRowSlack, oy1 = oy_mid + kVpRowSlack;
  if (oy0 < 0) oy0 = 0;
  if (oy1 > H - DH) oy1 = H - DH;
  if (oy0 > oy1) oy0 = oy1;
  for (int ox = 0; ox <= W - DW; ++ox) {
    float best = 0.0f;
    for (int oy = oy0; oy <= oy1; ++oy) {
      std::array<uint16_t, B * B> joint{};
      std::array<uint16_t, B> hw{};
      for (int v = 0; v < DH; ++v) {
        const uint8_t* ir = qi.data() + (oy + v) * W + ox;
        const uint8_t* dr = qd.data() + v * DW;
        for (int u = 0; u < DW; ++u) {
          ++joint[dr[u] * B + ir[u]];
          ++hw[ir[u]];
        }
      }
      const float mi = h_d + entropy_bits(hw, kN) - entropy_bits(joint, kN);
      if (mi > best) best = mi;
    }
    out[ox] = best;
  }
  return W - DW + 1;
}

template <int W, int H>
ColumnEstimate measure_vanishing_point(const Frame<W, H>& f, const FrameStats& st, float horizon_row) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  std::array<float, W / 2 + 1> prof{};
  const int n = vp_profile<W, H>(f, st, horizon_row, prof);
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

#define LRNAV_INSTANTIATE(W, H)                                                                    \
  template int vp_profile<W, H>(const Frame<W, H>&, const FrameStats&, float,                      \
                                std::array<float, W / 2 + 1>&);                                    \
  template ColumnEstimate measure_vanishing_point<W, H>(const Frame<W, H>&, const FrameStats&, float);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
