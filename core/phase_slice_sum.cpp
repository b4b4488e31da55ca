// SPDX-License-Identifier: MIT
#include "core/phase_slice_sum.h"

#include "core/frame_sizes.h"
#include "core/measure_entropy.h"
#include "core/simd4.h"

namespace lrnav {

namespace {
// atan(a / b) for 0 <= a <= b (b > 0), as a polynomial in t = a / b on [0, 1].
inline simd::f32x4 atan01(simd::f32x4 t) {
  const simd::f32x4 s = t * t;
  return ((((0.0208351f * s - 0.085133f) * s + 0.180141f) * s - 0.3302995f) * s + 0.999866f) * t;
}

inline simd::f32x4 abs4(simd::f32x4 v) {
  return reinterpret_cast<simd::f32x4>(reinterpret_cast<simd::i32x4>(v) & 0x7fffffff);
}

// phi = atan(gx / gy) in (-pi/2, pi/2]: pi/2 - atan(|gy| / |gx|) when |gx| > |gy|, with the
// sign of gx * gy (+pi/2 for gy = 0, 0 for gx = 0).
inline simd::f32x4 phase4(simd::f32x4 gx, simd::f32x4 gy) {
  using namespace simd;
  const f32x4 ax = abs4(gx), ay = abs4(gy);
  const i32x4 swap = ax > ay;
  const f32x4 num = swap ? ay : ax, den = swap ? ax : ay;
  const f32x4 t = num / (den > splat(0.0f) ? den : splat(1.0f));
  const f32x4 a = atan01(t);
  const f32x4 r = swap ? splat(1.5707963f) - a : a;
  // Sign: negative when gx and gy have opposite signs and gy is not zero.
  const i32x4 neg = ((gx < splat(0.0f)) & (gy > splat(0.0f))) | ((gx > splat(0.0f)) & (gy < splat(0.0f)));
  return neg ? -r : r;
}
}  // namespace

template <int W, int H>
int phase_slice_profile(const Frame<W, H>& f, std::array<float, W>& out) {
  using namespace simd;
  static_assert(W % 4 == 0, "rows are processed four pixels at a time");
  constexpr int w = entropy_slice_width(W);
  // Column sums of phi over the interior rows (the border columns have no gradient: 0).
  f32x4 col[W / 4] = {};
  for (int y = 1; y < H - 1; ++y) {
    const uint8_t* a = f.row(y - 1);
    const uint8_t* b = f.row(y);
    const uint8_t* c = f.row(y + 1);
    // The row's column sums s = a + 2b + c and differences d = c - a, padded by one zero.
    float s[W + 2], d[W + 2];
    s[0] = d[0] = s[W + 1] = d[W + 1] = 0.0f;
    for (int x = 0; x < W; ++x) {
      s[x + 1] = static_cast<float>(a[x] + 2 * b[x] + c[x]);
      d[x + 1] = static_cast<float>(c[x] - a[x]);
    }
    for (int x = 0; x < W; x += 4) {
      const f32x4 gx = load(s + x + 2) - load(s + x);
      const f32x4 gy = load(d + x) + 2.0f * load(d + x + 1) + load(d + x + 2);
      col[x / 4] += phase4(gx, gy);
    }
  }
  std::array<float, W> cs;
  for (int x = 0; x < W; x += 4) store(&cs[static_cast<size_t>(x)], col[x / 4]);
  cs[0] = cs[W - 1] = 0.0f;  // border columns: no Sobel
  float run = 0.0f;
  for (int x = 0; x < w; ++x) run += cs[static_cast<size_t>(x)];
  const int n = W - w + 1;
  out[0] = run;
  for (int s0 = 1; s0 < n; ++s0) {
    run += cs[static_cast<size_t>(s0 + w - 1)] - cs[static_cast<size_t>(s0 - 1)];
    out[static_cast<size_t>(s0)] = run;
  }
  return n;
}

template <int W, int H>
ColumnEstimate measure_phase_slice_sum(const Frame<W, H>& f, const FrameStats& st) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  std::array<float, W> ap{};
  const int n = phase_slice_profile<W, H>(f, ap);
  std::array<float, W> mag{};
  int best = 0;
  float sum = 0.0f;
  for (int i = 0; i < n; ++i) {
    const float v = ap[static_cast<size_t>(i)];
    mag[static_cast<size_t>(i)] = v < 0.0f ? -v : v;
    if (mag[static_cast<size_t>(i)] < mag[static_cast<size_t>(best)]) best = i;
    sum += mag[static_cast<size_t>(i)];
  }
  const float mean = sum / static_cast<float>(n);
  if (!(mean > 0.0f)) return e;
  float off = 0.0f;
  if (best > 0 && best < n - 1)
    off = parabolic_offset(mag[static_cast<size_t>(best - 1)], mag[static_cast<size_t>(best)],
                           mag[static_cast<size_t>(best + 1)]);
  constexpr float kCentre = 0.5f * static_cast<float>(entropy_slice_width(W) - 1);
  e.col = to_col32<W>(static_cast<float>(best) + off + kCentre);
  e.confidence = 1.0f - mag[static_cast<size_t>(best)] / mean;
  e.valid = e.confidence > 0.1f;
  return e;
}

#define LRNAV_INSTANTIATE(W, H)                                                              \
  template int phase_slice_profile<W, H>(const Frame<W, H>&, std::array<float, W>&);        \
  template ColumnEstimate measure_phase_slice_sum<W, H>(const Frame<W, H>&, const FrameStats&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
