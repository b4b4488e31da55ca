// SPDX-License-Identifier: MIT
// Time-to-collision, eq. 4.1, with optional warped refinement. See measure_ttc.h.
#include "core/measure_ttc.h"

#include <array>
#include <cmath>
#include <cstdint>

#include "core/frame_sizes.h"

namespace lrnav {
namespace {

// Sums of eq. 4.1 over the 2x2x2 cubes of two images given as rows of T (uint8_t or float).
// With s = a + b and e = b - a at the cube corners: 4 Ex = s10 - s00 + s11 - s01,
// 4 Ey = s01 - s00 + s11 - s10, 4 Et = e00 + e10 + e01 + e11; the cube centre lies at
// 2x = 2i + 2 - W, 2y = 2j + 2 - H from the image centre; g = (2x)(4Ex) + (2y)(4Ey) = 8 G and
// et = 4 Et. Then C = -sum(G Et) / sum(G^2) = -2 sum(g et) / sum(g^2).
template <int W, int H, class A, class S>
void cube_sums(const A* a, const uint8_t* b, S& sum_gg, S& sum_ge) {
  sum_gg = 0;
  sum_ge = 0;
  for (int j = 0; j + 1 < H; ++j) {
    const A* a0 = a + j * W;
    const A* a1 = a0 + W;
    const uint8_t* b0 = b + j * W;
    const uint8_t* b1 = b0 + W;
    using V = decltype(A{} + 0);  // int for uint8_t, float for float
    const V y2 = static_cast<V>(2 * j + 2 - H);
    S row_gg = 0;
    S row_ge = 0;
    for (int i = 0; i + 1 < W; ++i) {
      const V s00 = a0[i] + b0[i];
      const V s10 = a0[i + 1] + b0[i + 1];
      const V s01 = a1[i] + b1[i];
      const V s11 = a1[i + 1] + b1[i + 1];
      const V ex4 = s10 - s00 + s11 - s01;
      const V ey4 = s01 - s00 + s11 - s10;
      const V et4 = (b0[i] - a0[i]) + (b0[i + 1] - a0[i + 1]) + (b1[i] - a1[i]) + (b1[i + 1] - a1[i + 1]);
      const V x2 = static_cast<V>(2 * i + 2 - W);
      const V g = x2 * ex4 + y2 * ey4;  // |g| <= 2 * 64 * 1020 for 64-pixel frames: fits int
      row_gg += static_cast<S>(g) * static_cast<S>(g);
      row_ge += static_cast<S>(g) * static_cast<S>(et4);
    }
    sum_gg += row_gg;
    sum_ge += row_ge;
  }
}

// prev warped by the expansion s about the image centre: out(p) = prev(c + (p - c) / s),
// bilinear, clamped at the border.
template <int W, int H>
void warp_expand(const Frame<W, H>& prev, float s, std::array<float, static_cast<size_t>(W * H)>& out) {
  constexpr float kCx = 0.5f * static_cast<float>(W - 1);
  constexpr float kCy = 0.5f * static_cast<float>(H - 1);
  const float inv = 1.0f / s;
  for (int j = 0; j < H; ++j) {
    float y = kCy + (static_cast<float>(j) - kCy) * inv;
    y = y < 0.0f ? 0.0f : (y > static_cast<float>(H - 1) ? static_cast<float>(H - 1) : y);
    int y0 = static_cast<int>(y);
    if (y0 > H - 2) y0 = H - 2;
    const float fy = y - static_cast<float>(y0);
    const uint8_t* r0 = prev.row(y0);
    const uint8_t* r1 = prev.row(y0 + 1);
    float* o = out.data() + j * W;
    for (int i = 0; i < W; ++i) {
      float x = kCx + (static_cast<float>(i) - kCx) * inv;
      x = x < 0.0f ? 0.0f : (x > static_cast<float>(W - 1) ? static_cast<float>(W - 1) : x);
      int x0 = static_cast<int>(x);
      if (x0 > W - 2) x0 = W - 2;
      const float fx = x - static_cast<float>(x0);
      const float top = static_cast<float>(r0[x0]) + fx * static_cast<float>(r0[x0 + 1] - r0[x0]);
      const float bot = static_cast<float>(r1[x0]) + fx * static_cast<float>(r1[x0 + 1] - r1[x0]);
      o[i] = top + fy * (bot - top);
    }
  }
}

// Expansion s from the cube estimate of C (C = 2 (s - 1) / (s + 1)); 0 when |C| >= 2.
constexpr double scale_of(double c) { return (c > -2.0 && c < 2.0) ? (2.0 + c) / (2.0 - c) : 0.0; }

}  // namespace

template <int W, int H>
DistanceMeasure measure_ttc(const Frame<W, H>& prev, const Frame<W, H>& cur, float dt_s, const TtcParams& p) {
  DistanceMeasure out;
  if (!(dt_s > 0.0f) || !std::isfinite(dt_s)) return out;
  if (!distance_informative(prev) || !distance_informative(cur)) return out;

  constexpr double kCubes = static_cast<double>((W - 1) * (H - 1));
  int64_t gg = 0;
  int64_t ge = 0;
  cube_sums<W, H>(prev.px.data(), cur.px.data(), gg, ge);
  // mean G^2 = sum(g^2) / 64 / cubes
  if (static_cast<double>(gg) < static_cast<double>(p.min_mean_g2) * 64.0 * kCubes) return out;
  double s = scale_of(-2.0 * static_cast<double>(ge) / static_cast<double>(gg));

  std::array<float, static_cast<size_t>(W * H)> warped;
  for (int it = 0; it < p.refine && s > 0.5 && s < 2.0; ++it) {
    warp_expand(prev, static_cast<float>(s), warped);
    double fgg = 0.0;
    double fge = 0.0;
    cube_sums<W, H>(warped.data(), cur.px.data(), fgg, fge);
    if (!(fgg > 0.0)) break;
    s *= scale_of(-2.0 * fge / fgg);
  }
  if (!(s > 1.0) || !std::isfinite(s)) return out;  // not expanding: no contact ahead
  const double tau_s = static_cast<double>(dt_s) / (s - 1.0);
  if (!(tau_s > 0.0) || tau_s > static_cast<double>(p.max_tau_s)) return out;
  out.value = static_cast<float>(tau_s);
  out.valid = true;
  return out;
}

#define LRNAV_INSTANTIATE_TTC(W, H) \
  template DistanceMeasure measure_ttc<W, H>(const Frame<W, H>&, const Frame<W, H>&, float, const TtcParams&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE_TTC)
#undef LRNAV_INSTANTIATE_TTC

}  // namespace lrnav
