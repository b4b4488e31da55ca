// SPDX-License-Identifier: MIT
#include "core/measure_phase.h"

#include <cmath>

#include "core/frame_sizes.h"

namespace lrnav {

namespace {
constexpr float kSinVertical = 0.2588f;   // sin 15 deg
constexpr float kSinHorizontal = 0.1736f; // sin 10 deg
constexpr float kMinMagnitude = 30.0f;    // |g|; Sobel of sigma 2.5 noise is about 12
constexpr float kRelMagnitude = 0.15f;    // of the frame's strongest gradient
constexpr float kMinLever = 1.5f;         // rows from the horizon
constexpr float kS0 = 0.2079f;            // sin 12 deg
constexpr float kInvS02 = 1.0f / (kS0 * kS0);
}  // namespace

template <int W, int H>
void phase_edges(const Frame<W, H>& f, float horizon_row, PhaseEdges<W, H>& e) {
  std::array<float, W * H> gx{}, gy{};
  float maxmag2 = 0.0f;
  for (int y = 1; y < H - 1; ++y) {
    const uint8_t* a = f.row(y - 1);
    const uint8_t* b = f.row(y);
    const uint8_t* c = f.row(y + 1);
    for (int x = 1; x < W - 1; ++x) {
      const int sx = (a[x + 1] + 2 * b[x + 1] + c[x + 1]) - (a[x - 1] + 2 * b[x - 1] + c[x - 1]);
      const int sy = (c[x - 1] + 2 * c[x] + c[x + 1]) - (a[x - 1] + 2 * a[x] + a[x + 1]);
      gx[y * W + x] = static_cast<float>(sx);
      gy[y * W + x] = static_cast<float>(sy);
      const float m2 = static_cast<float>(sx * sx + sy * sy);
      if (m2 > maxmag2) maxmag2 = m2;
    }
  }
  float thr = kRelMagnitude * std::sqrt(maxmag2);
  if (thr < kMinMagnitude) thr = kMinMagnitude;
  const float thr2 = thr * thr;
  e.n = 0;
  e.total = 0.0f;
  for (int y = 1; y < H - 1; ++y) {
    const float lever = horizon_row - static_cast<float>(y);
    if (lever < kMinLever && lever > -kMinLever) continue;
    for (int x = 1; x < W - 1; ++x) {
      const int i = y * W + x;
      const float m2 = gx[i] * gx[i] + gy[i] * gy[i];
      if (m2 < thr2) continue;
      float jxx = 0.0f, jxy = 0.0f, jyy = 0.0f;
      for (int yy = y - 1; yy <= y + 1; ++yy) {
        if (yy < 1 || yy > H - 2) continue;
        for (int xx = x - 1; xx <= x + 1; ++xx) {
          if (xx < 1 || xx > W - 2) continue;
          const float u = gx[yy * W + xx], v = gy[yy * W + xx];
          jxx += u * u;
          jxy += u * v;
          jyy += v * v;
        }
      }
      const float tr = jxx + jyy;
      const float r = std::sqrt((jxx - jyy) * (jxx - jyy) + 4.0f * jxy * jxy);
      if (!(tr > 0.0f) || !(r > 0.0f)) continue;
      const float coherence = r / tr;
      // Gradient direction (cos t, sin t) from the double angle; edge direction (-sin t, cos t).
      const float c2 = (jxx - jyy) / r;
      float ct = std::sqrt(0.5f * (1.0f + c2));
      float st = std::sqrt(0.5f * (1.0f - c2 > 0.0f ? 1.0f - c2 : 0.0f));
      if (jxy < 0.0f) st = -st;
      const float ex = -st, ey = ct;
      const float aex = ex < 0 ? -ex : ex, aey = ey < 0 ? -ey : ey;
      if (aex < kSinVertical || aey < kSinHorizontal) continue;
      (void)ct;
      e.x[e.n] = static_cast<float>(x);
      e.y[e.n] = static_cast<float>(y);
      e.dx[e.n] = ex;
      e.dy[e.n] = ey;
      e.w[e.n] = std::sqrt(m2) * coherence;
      e.total += e.w[e.n];
      ++e.n;
    }
  }
}

template <int W, int H>
float phase_score(const PhaseEdges<W, H>& e, float horizon_row, float xv) {
  float s = 0.0f;
  for (int k = 0; k < e.n; ++k) {
    const float vx = xv - e.x[k], vy = horizon_row - e.y[k];
    const float cr = e.dx[k] * vy - e.dy[k] * vx;
    const float sin2 = cr * cr / (vx * vx + vy * vy);
    const float g = 1.0f - sin2 * kInvS02;
    if (g > 0.0f) s += e.w[k] * g;
  }
  return s;
}

template <int W, int H>
ColumnEstimate measure_phase(const Frame<W, H>& f, const FrameStats& st, float horizon_row) {
  ColumnEstimate est;
  if (!informative(st)) return est;
  static_assert(sizeof(PhaseEdges<W, H>) < 6 * 4 * 64 * 48 + 64, "edge list stays on the stack");
  PhaseEdges<W, H> e;
  phase_edges<W, H>(f, horizon_row, e);
  if (e.n < 3 || !(e.total > 0.0f)) return est;
  // Coarse: every column centre; then 1/8 pixel within +-1/2 pixel, then a parabola.
  int best = 0;
  float bests = -1.0f;
  for (int c = 0; c < W; ++c) {
    const float s = phase_score<W, H>(e, horizon_row, static_cast<float>(c));
    if (s > bests) { bests = s; best = c; }
  }
  constexpr int kFine = 9;
  constexpr float kStep = 0.125f;
  std::array<float, kFine> fs{};
  int fb = 0;
  const float base = static_cast<float>(best);
  for (int k = 0; k < kFine; ++k) {
    const float xv = base + kStep * static_cast<float>(k - kFine / 2);
    fs[k] = phase_score<W, H>(e, horizon_row, xv);
    if (fs[k] > fs[fb]) fb = k;
  }
  float off = 0.0f;
  if (fb > 0 && fb < kFine - 1) off = parabolic_offset(fs[fb - 1], fs[fb], fs[fb + 1]);
  float col = base + kStep * (static_cast<float>(fb - kFine / 2) + off);
  if (col < -0.5f) col = -0.5f;
  if (col > static_cast<float>(W) - 0.5f) col = static_cast<float>(W) - 0.5f;
  est.col = to_col32<W>(col);
  est.confidence = fs[fb] / e.total;
  if (est.confidence > 1.0f) est.confidence = 1.0f;
  est.valid = est.confidence > 0.1f;
  return est;
}

#define LRNAV_INSTANTIATE(W, H)                                                             \
  template void phase_edges<W, H>(const Frame<W, H>&, float, PhaseEdges<W, H>&);          \
  template float phase_score<W, H>(const PhaseEdges<W, H>&, float, float);                 \
  template ColumnEstimate measure_phase<W, H>(const Frame<W, H>&, const FrameStats&, float);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
