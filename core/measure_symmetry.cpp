// SPDX-License-Identifier: MIT
#include "core/measure_symmetry.h"

#include "core/frame_sizes.h"
#include "core/histogram.h"

namespace lrnav {

template <int W, int H>
int symmetry_profile(const Frame<W, H>& f, const FrameStats& st, std::array<float, 2 * W>& out) {
  constexpr int K = symmetry_half_width(W);
  constexpr int B = kSymmetryBins;
  constexpr uint32_t kPairs = static_cast<uint32_t>(K * H);
  const Quantiser<B> q(st);
  Frame<W, H> qf;
  for (int i = 0; i < W * H; ++i) qf.px[i] = q(f.px[i]);
  const int n = 2 * W - 1;
  for (int j = 0; j < n; ++j) {
    // Axis a = j / 2. Left pixel of pair k: floor((j - 1) / 2) - k, right: ceil((j + 1) / 2) + k.
    const int l0 = (j % 2 == 0) ? j / 2 - 1 : (j - 1) / 2;
    const int r0 = (j % 2 == 0) ? j / 2 + 1 : (j + 1) / 2;
    if (l0 - (K - 1) < 0 || r0 + (K - 1) >= W) { out[j] = -1.0f; continue; }
    std::array<uint16_t, B * B> joint{};
    std::array<uint16_t, B> hl{}, hr{};
    for (int y = 0; y < H; ++y) {
      const uint8_t* r = qf.row(y);
      for (int k = 0; k < K; ++k) {
        const uint8_t a = r[l0 - k], b = r[r0 + k];
        ++joint[a * B + b];
        ++hl[a];
        ++hr[b];
      }
    }
    const float mi = entropy_bits(hl, kPairs) + entropy_bits(hr, kPairs) - entropy_bits(joint, kPairs);
    out[j] = mi > 0.0f ? mi : 0.0f;
  }
  return n;
}

template <int W, int H>
ColumnEstimate measure_symmetry(const Frame<W, H>& f, const FrameStats& st) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  std::array<float, 2 * W> prof{};
  const int n = symmetry_profile<W, H>(f, st, prof);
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

#define LRNAV_INSTANTIATE(W, H)                                                                        \
  template int symmetry_profile<W, H>(const Frame<W, H>&, const FrameStats&, std::array<float, 2 * W>&); \
  template ColumnEstimate measure_symmetry<W, H>(const Frame<W, H>&, const FrameStats&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
