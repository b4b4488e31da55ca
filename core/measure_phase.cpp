// SPDX-License-Identifier: MIT
#include "core/measure_phase.h"

#include <cmath>
#include <cstdint>

#include "core/frame_sizes.h"
#include "core/simd4.h"

namespace lrnav {

namespace {
constexpr float kSinVertical = 0.2588f;   // sin 15 deg
constexpr float kSinHorizontal = 0.1736f; // sin 10 deg
// The same tests on the double angle c2 = cos 2t = (Jxx - Jyy) / r, no square root:
// |ex| = |sin t| < sin 15  <=>  c2 > 1 - 2 sin^2 15;  |ey| = |cos t| < sin 10  <=>  c2 < 2 sin^2 10 - 1.
constexpr float kC2Max = 1.0f - 2.0f * kSinVertical * kSinVertical;
constexpr float kC2Min = 2.0f * kSinHorizontal * kSinHorizontal - 1.0f;
constexpr float kMinMagnitude = 30.0f;    // |g|; Sobel of sigma 2.5 noise is about 12
constexpr float kRelMagnitude = 0.15f;    // of the frame's strongest gradient
constexpr float kMinLever = 1.5f;         // rows from the horizon
constexpr float kS0 = 0.2079f;            // sin 12 deg
constexpr float kS02 = kS0 * kS0;
constexpr float kInvS02 = 1.0f / kS02;
constexpr float kS0C0 = 0.2036f;  // s0 sqrt(1 - s0^2) = 0.20336, rounded up: the support may only grow
constexpr float kUnbounded = 1e9f;

// Lane-wise square root (GCC's vector extensions have none; four scalar roots per group of
// four edges).
inline simd::f32x4 sqrt4(simd::f32x4 v) {
  return simd::f32x4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
}


// Sobel gradients of the interior pixels (zero on the border rows and columns), from the
// column sums s = a + 2b + c and differences d = c - a of each row's three rows, in int16
// lanes of eight (|s| <= 1020, |g| <= 1020), converted to float for the products (exact).
// Returns the largest squared magnitude.
using i16x8 = int16_t __attribute__((vector_size(16)));

inline i16x8 load16(const int16_t* p) {
  i16x8 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store16(int16_t* p, i16x8 v) { __builtin_memcpy(p, &v, sizeof v); }

// Eight int16 lanes as two float vectors: interleaving a lane with itself and shifting the
// 32-bit lane right by 16 sign-extends it (punpcklwd + psrad on SSE2, zip + sshr on NEON).
inline void widen_i16(i16x8 v, simd::f32x4& lo, simd::f32x4& hi) {
  using namespace simd;
  lo = __builtin_convertvector(reinterpret_cast<i32x4>(__builtin_shufflevector(v, v, 0, 0, 1, 1, 2, 2, 3, 3)) >> 16, f32x4);
  hi = __builtin_convertvector(reinterpret_cast<i32x4>(__builtin_shufflevector(v, v, 4, 4, 5, 5, 6, 6, 7, 7)) >> 16, f32x4);
}

// Per interior row: the gradients (gx, gy, zero in the border columns) in registers, and
// from them the squared magnitude |g|^2 and the products gx^2, gx gy, gy^2 the structure
// tensor sums (zero in the border rows and columns). All are integers below 2^24 (|g| <= 1020; a tensor entry sums nine products),
// so every float here is exact and the sums below do not depend on their order.
// Returns the largest squared magnitude.
template <int W, int H>
float sobel(const Frame<W, H>& f, float* m2, float* pxx, float* pxy, float* pyy) {
  using namespace simd;
  static_assert((W * H) % 16 == 0 && W % 8 == 0);
  int16_t img[W * H];
#pragma GCC unroll 4
  for (int i = 0; i < W * H; i += 16) {
    u8x16 v;
    __builtin_memcpy(&v, f.px.data() + i, sizeof v);
    const u8x16 z{};
    store16(img + i, reinterpret_cast<i16x8>(
        __builtin_shufflevector(v, z, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23)));
    store16(img + i + 8, reinterpret_cast<i16x8>(
        __builtin_shufflevector(v, z, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31)));
  }
  f32x4 mx = splat(0.0f);
  for (int x = 0; x < W; ++x) {
    pxx[x] = pxy[x] = pyy[x] = m2[x] = 0.0f;
    const int l = (H - 1) * W + x;
    pxx[l] = pxy[l] = pyy[l] = m2[l] = 0.0f;
  }
  // The border columns: lane 0 of the first eight pixels and lane 7 of the last eight.
  constexpr int16_t kAll = -1;
  const i16x8 keep_first{0, kAll, kAll, kAll, kAll, kAll, kAll, kAll};
  const i16x8 keep_last{kAll, kAll, kAll, kAll, kAll, kAll, kAll, 0};
  const i16x8 keep_all = keep_first | keep_last;
  const i16x8 z16{};
  for (int y = 1; y < H - 1; ++y) {
    const int16_t* a = img + (y - 1) * W;
    const int16_t* b = img + y * W;
    const int16_t* c = img + (y + 1) * W;
    int16_t sp[W + 16], dp[W + 16];  // padded by 8 on both sides
    store16(sp, z16);
    store16(dp, z16);
    store16(sp + W + 8, z16);
    store16(dp + W + 8, z16);
#pragma GCC unroll 8
    for (int x = 0; x < W; x += 8) {
      const i16x8 va = load16(a + x), vb = load16(b + x), vc = load16(c + x);
      store16(sp + 8 + x, va + vb + vb + vc);
      store16(dp + 8 + x, vc - va);
    }
    const int o = y * W;
#pragma GCC unroll 8
    for (int x = 0; x < W; x += 8) {
      const i16x8 keep = (x == 0 ? keep_first : keep_all) & (x == W - 8 ? keep_last : keep_all);
      const i16x8 u = (load16(sp + 9 + x) - load16(sp + 7 + x)) & keep;
      const i16x8 d = load16(dp + 8 + x);
      const i16x8 v = (load16(dp + 7 + x) + d + d + load16(dp + 9 + x)) & keep;
      f32x4 u4[2], v4[2];
      widen_i16(u, u4[0], u4[1]);
      widen_i16(v, v4[0], v4[1]);
#pragma GCC unroll 2
      for (int h = 0; h < 2; ++h) {
        const int i = o + x + 4 * h;
        const f32x4 uu = u4[h] * u4[h], vv = v4[h] * v4[h];
        const f32x4 m = uu + vv;
        store(pxx + i, uu);
        store(pxy + i, u4[h] * v4[h]);
        store(pyy + i, vv);
        store(m2 + i, m);
        mx = mx > m ? mx : m;
      }
    }
  }
  float best = 0.0f;
  for (int k = 0; k < 4; ++k) best = mx[k] > best ? mx[k] : best;
  return best;
}
}  // namespace

template <int W, int H>
void phase_edges(const Frame<W, H>& f, float horizon_row, PhaseEdges<W, H>& e) {
  using namespace simd;
  static_assert(W % 4 == 0, "rows are processed four pixels at a time");
  constexpr int N = W * H;
  // |g|^2 and the products gx^2, gx gy, gy^2 of every pixel. The border columns are zero, so
  // a row's first and last pixels see zeros across the wrap in the horizontal 3-sums (whose
  // indices i - 1 .. i + 4 stay inside rows 0 .. H - 1).
  float m2[N], pxx[N], pxy[N], pyy[N];
  const float maxm2 = sobel<W, H>(f, m2, pxx, pxy, pyy);
  float thr = kRelMagnitude * std::sqrt(maxm2);
  if (thr < kMinMagnitude) thr = kMinMagnitude;
  const f32x4 thr2 = splat(thr * thr);
  // Structure tensor: horizontal 3-sums of the products for every row, vertical 3-sums at
  // the pixels tested (rows 0 and H - 1 of the horizontal sums are zero).
  float hxx[N], hxy[N], hyy[N];
  for (int i = 0; i < W; i += 4) {
    store(hxx + i, splat(0.0f)); store(hxy + i, splat(0.0f)); store(hyy + i, splat(0.0f));
    store(hxx + N - W + i, splat(0.0f)); store(hxy + N - W + i, splat(0.0f)); store(hyy + N - W + i, splat(0.0f));
  }
  for (int y = 1; y < H - 1; ++y) {
#pragma GCC unroll 16
    for (int x = 0; x < W; x += 4) {
      const int i = y * W + x;
      store(hxx + i, load(pxx + i - 1) + load(pxx + i) + load(pxx + i + 1));
      store(hxy + i, load(pxy + i - 1) + load(pxy + i) + load(pxy + i + 1));
      store(hyy + i, load(pyy + i - 1) + load(pyy + i) + load(pyy + i + 1));
    }
  }
  // The orientation tests on c2 = dd / r without the square root: c2 > C (C > 0) is
  // dd > 0 and dd^2 > C^2 r^2; c2 < Cmin (Cmin < 0) is dd < 0 and dd^2 > Cmin^2 r^2.
  const f32x4 zero = splat(0.0f);
  const f32x4 cmax2 = splat(kC2Max * kC2Max), cmin2 = splat(kC2Min * kC2Min);
  e.n = 0;
  e.total = 0.0f;
  for (int y = 1; y < H - 1; ++y) {
    const float lever = horizon_row - static_cast<float>(y);
    if (lever < kMinLever && lever > -kMinLever) continue;
#pragma GCC unroll 16
    for (int x = 0; x < W; x += 4) {
      const int i = y * W + x;
      const f32x4 m = load(m2 + i);
      const i32x4 strong = m >= thr2;
      if (!any(strong)) continue;  // most groups: no edge pixel, no tensor needed
      const f32x4 jxx = load(hxx + i - W) + load(hxx + i) + load(hxx + i + W);
      const f32x4 jxy = load(hxy + i - W) + load(hxy + i) + load(hxy + i + W);
      const f32x4 jyy = load(hyy + i - W) + load(hyy + i) + load(hyy + i + W);
      const f32x4 tr = jxx + jyy, dd = jxx - jyy;
      const f32x4 r2 = dd * dd + 4.0f * jxy * jxy;
      const f32x4 d2 = dd * dd;
      const i32x4 steep = (dd > zero) & (d2 > cmax2 * r2);  // within 15 deg of vertical
      const i32x4 flat = (dd < zero) & (d2 > cmin2 * r2);   // within 10 deg of horizontal
      // (tr > 0 follows from strong: tr includes the pixel's own |g|^2 >= 30^2.)
      const i32x4 keep = strong & (r2 > zero) & ~steep & ~flat;
      if (!any(keep)) continue;
      // Kept pixels are appended with their raw quantities (the lists double as scratch:
      // x, lever, Jxx - Jyy, Jxy, |g|^2, r^2, trace); the per-edge stage below turns them
      // into the edge parameters four edges at a time.
#pragma GCC unroll 4
      for (int l = 0; l < 4; ++l) {
        if (!keep[l]) continue;
        const int k = e.n++;
        e.x[k] = static_cast<float>(x + l);
        e.lever2[k] = lever;
        e.uc[k] = dd[l];
        e.f[k] = jxy[l];
        e.w[k] = m[l];
        e.lo[k] = r2[l];
        e.hi[k] = tr[l];
      }
    }
  }
  // Pad to a whole group of four with a harmless pixel (finite results), then compute the
  // parameters of every edge in float lanes. Same operations, same order as one edge at a
  // time: the parameters are bit for bit those of the scalar formulas.
  const int n4 = (e.n + 3) & ~3;
  for (int k = e.n; k < n4; ++k) {
    e.x[k] = 0.0f; e.lever2[k] = 2.0f; e.uc[k] = 1.0f; e.f[k] = 0.0f;
    e.w[k] = 1.0f; e.lo[k] = 1.0f; e.hi[k] = 1.0f;
  }
  const i32x4 unbounded_lo = reinterpret_cast<i32x4>(splat(-kUnbounded));
  const i32x4 unbounded_hi = reinterpret_cast<i32x4>(splat(kUnbounded));
  for (int k = 0; k < n4; k += 4) {
    const f32x4 xf = load(&e.x[k]), lever = load(&e.lever2[k]), dd = load(&e.uc[k]);
    const f32x4 jxy = load(&e.f[k]), m = load(&e.w[k]), r2 = load(&e.lo[k]), tr = load(&e.hi[k]);
    const f32x4 r = sqrt4(r2);
    const f32x4 c2 = dd / r;  // cos 2t, t the gradient angle
    // Edge direction (ex, ey) = (-sin t, cos t); ey^2 = (1 + c2) / 2; tan t from the
    // double angle: tan t = sin 2t / (1 + cos 2t) = 2 Jxy / (r + Jxx - Jyy).
    const f32x4 ey2 = 0.5f * (1.0f + c2);
    const f32x4 tan_t = 2.0f * jxy / (r + dd);
    const f32x4 uc = -tan_t * lever;  // the edge line meets the horizon at x + uc
    const f32x4 w = sqrt4(m) * r / tr;
    // Support: ey^2 (u - uc)^2 < s0^2 (u^2 + L^2) is (ey^2 - s0^2) u^2 - 2 ey^2 uc u + ... < 0,
    // whose discriminant reduces to s0^2 L^2 (1 - s0^2) since ey^2 uc^2 = ex^2 L^2.
    const f32x4 a = ey2 - kS02;
    const f32x4 abs_lever = reinterpret_cast<f32x4>(reinterpret_cast<i32x4>(lever) & 0x7fffffff);
    const f32x4 mid = ey2 * uc / a, half = abs_lever * kS0C0 / a;
    const i32x4 bounded = a > splat(1e-6f);
    const i32x4 lo = reinterpret_cast<i32x4>(xf + mid - half), hi = reinterpret_cast<i32x4>(xf + mid + half);
    store(&e.lever2[k], lever * lever);
    store(&e.uc[k], uc);
    store(&e.f[k], ey2 * kInvS02);
    store(&e.w[k], w);
    const f32x4 lo_f = reinterpret_cast<f32x4>((lo & bounded) | (unbounded_lo & ~bounded));
    const f32x4 hi_f = reinterpret_cast<f32x4>((hi & bounded) | (unbounded_hi & ~bounded));
    store(&e.lo[k], lo_f);
    store(&e.hi[k], hi_f);
    // The whole columns of the support inside the frame: c0 = ceil(max(lo, 0)) (at most W),
    // c1 = floor(min(hi, W - 1)), -1 when hi < 0; c1 < c0 when the support misses the frame.
    f32x4 lc = lo_f > splat(0.0f) ? lo_f : splat(0.0f);
    lc = lc < splat(static_cast<float>(W)) ? lc : splat(static_cast<float>(W));
    const i32x4 t0 = __builtin_convertvector(lc, i32x4);
    const i32x4 c0 = t0 - (__builtin_convertvector(t0, f32x4) < lc);
    const f32x4 hc = hi_f < splat(static_cast<float>(W - 1)) ? hi_f : splat(static_cast<float>(W - 1));
    const i32x4 neg = hc < splat(0.0f);
    const i32x4 c1 = (__builtin_convertvector(hc, i32x4) & ~neg) | neg;  // neg lanes are -1
    using i16x4 = int16_t __attribute__((vector_size(8)));
    const i16x4 c0s = __builtin_convertvector(c0, i16x4), c1s = __builtin_convertvector(c1, i16x4);
    __builtin_memcpy(&e.c0[k], &c0s, sizeof c0s);
    __builtin_memcpy(&e.c1[k], &c1s, sizeof c1s);
    store(&e.u0[k], __builtin_convertvector(c0, f32x4) - xf);
  }
#pragma GCC unroll 4
  for (int k = 0; k < e.n; ++k) e.total += e.w[k];  // in list order, as before
  for (int k = e.n; k < n4; ++k) {  // the pad: no weight, empty support
    e.w[k] = 0.0f;
    e.lo[k] = kUnbounded;
    e.hi[k] = -kUnbounded;
    e.c0[k] = 0;
    e.c1[k] = -1;
    e.u0[k] = 0.0f;
  }
}

namespace {
template <int W, int H>
inline float vote(const PhaseEdges<W, H>& e, int k, float xv) {
  const float u = xv - e.x[k], du = u - e.uc[k];
  return 1.0f - e.f[k] * du * du / (u * u + e.lever2[k]);
}
}  // namespace

template <int W, int H>
float phase_score(const PhaseEdges<W, H>& e, float horizon_row, float xv) {
  (void)horizon_row;  // the levers are stored with the edges
  float s = 0.0f;
  for (int k = 0; k < e.n; ++k) {
    const float g = vote(e, k, xv);
    if (g > 0.0f) s += e.w[k] * g;
  }
  return s;
}

namespace {
// The vote of edge k at four columns xv (lanes), zero outside its support.
template <int W, int H>
inline simd::f32x4 vote4(const PhaseEdges<W, H>& e, int k, simd::f32x4 xv) {
  using namespace simd;
  const f32x4 u = xv - splat(e.x[k]), du = u - splat(e.uc[k]);
  return positive_part(splat(1.0f) - splat(e.f[k]) * du * du / (u * u + splat(e.lever2[k])));
}
}  // namespace

template <int W, int H>
void phase_profile(const PhaseEdges<W, H>& e, std::array<float, W>& out) {
  using namespace simd;
  // Lanes are four consecutive columns starting at the first whole column of the edge's
  // support, [c0, c1] (most supports are 8-16 columns wide; grouping edges instead would
  // visit the union of four supports). The last window may run past the support (votes of
  // zero) and past the frame (into the pad).
  float acc[W + 4] = {};
  const f32x4 lane = {0.0f, 1.0f, 2.0f, 3.0f};
  for (int k = 0; k < e.n; ++k) {
    const int c0 = e.c0[k], c1 = e.c1[k];
    if (c1 < c0) continue;
    const f32x4 w = splat(e.w[k]), uc = splat(e.uc[k]);
    const f32x4 fk = splat(e.f[k]), l2 = splat(e.lever2[k]);
    f32x4 u = splat(e.u0[k]) + lane;
    for (int c = c0; c <= c1; c += 4) {
      const f32x4 du = u - uc;
      store(acc + c, load(acc + c) + w * positive_part(1.0f - fk * du * du / (u * u + l2)));
      u += 4.0f;
    }
  }
  for (int c = 0; c < W; ++c) out[c] = acc[c];
}

template <int W, int H>
ColumnEstimate measure_phase(const Frame<W, H>& f, const FrameStats& st, float horizon_row) {
  ColumnEstimate est;
  if (!informative(st)) return est;
  static_assert(sizeof(PhaseEdges<W, H>) < (8 * 4 + 2 * 2) * 64 * 48 + 64, "edge list stays on the stack");
  PhaseEdges<W, H> e;
  phase_edges<W, H>(f, horizon_row, e);
  if (e.n < 3 || !(e.total > 0.0f)) return est;
  // Coarse: every column centre (each edge votes into its support only); then 1/8 pixel
  // within +-1/2 pixel, over the edges whose support reaches it, then a parabola.
  std::array<float, W> prof;
  phase_profile<W, H>(e, prof);
  int best = 0;
  for (int c = 1; c < W; ++c)
    if (prof[c] > prof[best]) best = c;
  constexpr int kFine = 9;
  constexpr int kFineHalf = kFine / 2;  // points either side of the coarse column
  constexpr float kStep = 0.125f;
  // The middle point is the coarse column itself: prof[best] is that sum already (the same
  // votes of the same edges in the same order; the other edges add exact zeros).
  std::array<float, kFine> fs{};
  {
    using namespace simd;
    const f32x4 q = f32x4{1.0f, 2.0f, 3.0f, 4.0f} * kStep;
    const f32x4 xl = splat(static_cast<float>(best)) - q, xr = splat(static_cast<float>(best)) + q;
    f32x4 al = splat(0.0f), ar = al;
    const float lo = static_cast<float>(best) - 0.5f, hi = static_cast<float>(best) + 0.5f;
    for (int k = 0; k < e.n; ++k) {
      if (e.hi[k] < lo || e.lo[k] > hi) continue;
      const f32x4 w = splat(e.w[k]);
      al += w * vote4(e, k, xl);
      ar += w * vote4(e, k, xr);
    }
    for (int j = 0; j < kFineHalf; ++j) {
      fs[kFineHalf - 1 - j] = al[j];
      fs[kFineHalf + 1 + j] = ar[j];
    }
    fs[kFineHalf] = prof[best];
  }
  const float base = static_cast<float>(best);
  int fb = 0;
  for (int j = 1; j < kFine; ++j)
    if (fs[j] > fs[fb]) fb = j;
  float off = 0.0f;
  if (fb > 0 && fb < kFine - 1) off = parabolic_offset(fs[fb - 1], fs[fb], fs[fb + 1]);
  const int dfb = fb - kFineHalf;
  float col = base + kStep * (static_cast<float>(dfb) + off);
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
  template void phase_profile<W, H>(const PhaseEdges<W, H>&, std::array<float, W>&);       \
  template ColumnEstimate measure_phase<W, H>(const Frame<W, H>&, const FrameStats&, float);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
