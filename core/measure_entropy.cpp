// SPDX-License-Identifier: MIT
#include "core/measure_entropy.h"

#include "core/frame_sizes.h"
#include "core/histogram.h"

namespace lrnav {

template <int W, int H>
int entropy_profile(const Frame<W, H>& f, const FrameStats& st, std::array<float, W>& out) {
  constexpr int kSlice = entropy_slice_width(W);
  static_assert(kSlice < W);
  const Quantiser<kEntropyBins> q(st);
  // Per-column histograms, then a sliding sum over kSlice columns.
  std::array<std::array<uint16_t, kEntropyBins>, W> colh{};
  for (int y = 0; y < H; ++y) {
    const uint8_t* r = f.row(y);
    for (int x = 0; x < W; ++x) ++colh[x][q(r[x])];
  }
  std::array<uint16_t, kEntropyBins> h{};
  for (int x = 0; x < kSlice; ++x)
    for (int b = 0; b < kEntropyBins; ++b) h[b] = static_cast<uint16_t>(h[b] + colh[x][b]);
  const int n = W - kSlice + 1;
  constexpr uint32_t kTotal = static_cast<uint32_t>(kSlice * H);
  for (int s = 0; s < n; ++s) {
    if (s > 0) {
      for (int b = 0; b < kEntropyBins; ++b)
        h[b] = static_cast<uint16_t>(h[b] - colh[s - 1][b] + colh[s + kSlice - 1][b]);
    }
    out[s] = entropy_bits(h, kTotal);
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
