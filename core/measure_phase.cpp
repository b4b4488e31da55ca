// SPDX-License-Identifier: MIT
#include "core/measure_phase.h"

#include "core/frame_sizes.h"

namespace lrnav {

namespace {
constexpr float kTanVertical = 0.27f;   // |gy| < 0.27 |gx|: edge within 15 deg of vertical
constexpr float kTanHorizontal = 0.18f; // |gx| < 0.18 |gy|: edge within 10 deg of horizontal
constexpr float kMinMagnitude = 30.0f;  // |gx| + |gy|; Sobel of sigma 2.5 noise is about 12
constexpr float kRelMagnitude = 0.15f;  // of the frame's strongest gradient
constexpr float kMinLever = 1.5f;       // rows from the horizon
}  // namespace

template <int W, int H>
float phase_votes(const Frame<W, H>& f, float horizon_row, std::array<float, 2 * W>& votes) {
  votes.fill(0.0f);
  std::array<int16_t, W * H> gxs{}, gys{};
  int maxmag = 0;
  for (int y = 1; y < H - 1; ++y) {
    const uint8_t* a = f.row(y - 1);
    const uint8_t* b = f.row(y);
    const uint8_t* c = f.row(y + 1);
    for (int x = 1; x < W - 1; ++x) {
      const int gx = (a[x + 1] + 2 * b[x + 1] + c[x + 1]) - (a[x - 1] + 2 * b[x - 1] + c[x - 1]);
      const int gy = (c[x - 1] + 2 * c[x] + c[x + 1]) - (a[x - 1] + 2 * a[x] + a[x + 1]);
      gxs[y * W + x] = static_cast<int16_t>(gx);
      gys[y * W + x] = static_cast<int16_t>(gy);
      const int m = (gx < 0 ? -gx : gx) + (gy < 0 ? -gy : gy);
      if (m > maxmag) maxmag = m;
    }
  }
  const float thr = static_cast<float>(maxmag) * kRelMagnitude > kMinMagnitude
                        ? static_cast<float>(maxmag) * kRelMagnitude
                        : kMinMagnitude;
  float total = 0.0f;
  const int cells = 2 * W - 1;  // cell j centred at column j / 2
  for (int y = 1; y < H - 1; ++y) {
    const float lever = horizon_row - static_cast<float>(y);
    if (lever < kMinLever && lever > -kMinLever) continue;
    for (int x = 1; x < W - 1; ++x) {
      const float gx = gxs[y * W + x], gy = gys[y * W + x];
      const float agx = gx < 0 ? -gx : gx, agy = gy < 0 ? -gy : gy;
      const float mag = agx + agy;
      if (mag < thr) continue;
      if (agy < kTanVertical * agx || agx < kTanHorizontal * agy) continue;
      const float xh = static_cast<float>(x) + lever * (-gy / gx);
      const float u = 2.0f * xh;
      if (!(u >= 0.0f && u <= static_cast<float>(cells - 1))) continue;
      const int j = static_cast<int>(u);
      const float fr = u - static_cast<float>(j);
      votes[j] += mag * (1.0f - fr);
      if (j + 1 < cells) votes[j + 1] += mag * fr;
      total += mag;
    }
  }
  return total;
}

template <int W, int H>
ColumnEstimate measure_phase(const Frame<W, H>& f, const FrameStats& st, float horizon_row) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  std::array<float, 2 * W> v{};
  const float total = phase_votes<W, H>(f, horizon_row, v);
  if (total <= 0.0f) return e;
  constexpr int n = 2 * W - 1;
  std::array<float, 2 * W> s{};
  for (int j = 0; j < n; ++j) {
    const float l = j > 0 ? v[j - 1] : 0.0f, r = j + 1 < n ? v[j + 1] : 0.0f;
    s[j] = l + 2.0f * v[j] + r;
  }
  int best = 0;
  for (int j = 1; j < n; ++j)
    if (s[j] > s[best]) best = j;
  float off = 0.0f;
  if (best > 0 && best < n - 1) off = parabolic_offset(s[best - 1], s[best], s[best + 1]);
  e.col = to_col32<W>(0.5f * (static_cast<float>(best) + off));
  // Confidence: the share of the votes within one pixel of the peak.
  float near = 0.0f;
  for (int j = best - 2; j <= best + 2; ++j)
    if (j >= 0 && j < n) near += v[j];
  e.confidence = near / total;
  e.valid = e.confidence > 0.05f;
  return e;
}

#define LRNAV_INSTANTIATE(W, H)                                                             \
  template float phase_votes<W, H>(const Frame<W, H>&, float, std::array<float, 2 * W>&); \
  template ColumnEstimate measure_phase<W, H>(const Frame<W, H>&, const FrameStats&, float);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
