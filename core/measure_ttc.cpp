// SPDX-License-Identifier: MIT
// Time-to-collision, eq. 4.1, with optional window, FOE and warped refinement. See measure_ttc.h.
#include "core/measure_ttc.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/frame_sizes.h"

namespace lrnav {
namespace {

// Exact integer sums of eq. 4.1 over every cube, FOE at the image centre.
// With s = a + b and e = b - a at the cube corners: 4 Ex = s10 - s00 + s11 - s01,
// 4 Ey = s01 - s00 + s11 - s10, 4 Et = e00 + e10 + e01 + e11; the cube centre lies at
// 2x = 2i + 2 - W, 2y = 2j + 2 - H from the image centre; g = (2x)(4Ex) + (2y)(4Ey) = 8 G and
// et = 4 Et. Then C = -sum(G Et) / sum(G^2) = -2 sum(g et) / sum(g^2).
template <int W, int H>
void integer_sums(const Frame<W, H>& a, const Frame<W, H>& b, int64_t& sum_gg, int64_t& sum_ge) {
  sum_gg = 0;
  sum_ge = 0;
  for (int j = 0; j + 1 < H; ++j) {
    const uint8_t* a0 = a.row(j);
    const uint8_t* a1 = a.row(j + 1);
    const uint8_t* b0 = b.row(j);
    const uint8_t* b1 = b.row(j + 1);
    const int y2 = 2 * j + 2 - H;
    int64_t row_gg = 0;
    int64_t row_ge = 0;
    for (int i = 0; i + 1 < W; ++i) {
      const int s00 = a0[i] + b0[i];
      const int s10 = a0[i + 1] + b0[i + 1];
      const int s01 = a1[i] + b1[i];
      const int s11 = a1[i + 1] + b1[i + 1];
      const int ex4 = s10 - s00 + s11 - s01;
      const int ey4 = s01 - s00 + s11 - s10;
      const int et4 = (b0[i] - a0[i]) + (b0[i + 1] - a0[i + 1]) + (b1[i] - a1[i]) + (b1[i + 1] - a1[i + 1]);
      const int x2 = 2 * i + 2 - W;
      const int g = x2 * ex4 + y2 * ey4;  // |g| <= 2 * 64 * 1020 for 64-pixel frames: fits int
      row_gg += static_cast<int64_t>(g) * g;
      row_ge += static_cast<int64_t>(g) * et4;
    }
    sum_gg += row_gg;
    sum_ge += row_ge;
  }
}

// Cubes (i, j), i in [i0, i1), j in [j0, j1), of a against b (grey levels as floats), G about the
// FOE (fx, fy) in pixel coordinates. Returns sums of G^2 and G Et (true units, not scaled).
// Per row the sums s = a + b and differences e = b - a are formed once, over the columns the
// cubes read (whole groups of four from i0 rounded down to one past i1 rounded up; the lower
// row of one band of cubes is the upper row of the next), and the cubes of a band are taken
// four at a time in SSE2 / NEON-sized vectors (GCC vector extensions, lanes past i1 masked),
// so a cube costs about two instructions.
using v4f = float __attribute__((vector_size(16)));
using v4i = int32_t __attribute__((vector_size(16)));

template <int W>
using PaddedRow = std::array<float, static_cast<size_t>(W + 8)>;  // room for a 4-lane load at W - 1

inline v4f load4(const float* p) {
  v4f v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
// Rows [r0, r1] of f as floats (whole rows: a loop of W that GCC vectorises).
template <int W, int H>
void float_rows(const Frame<W, H>& f, int r0, int r1, std::array<float, static_cast<size_t>(W * H)>& out) {
  for (int j = r0; j <= r1; ++j) {
    const uint8_t* r = f.row(j);
    float* o = out.data() + j * W;
    for (size_t i = 0; i < static_cast<size_t>(W); ++i) o[i] = static_cast<float>(r[i]);
  }
}

// The groups of four columns that hold columns i0 .. i1 (i1 the last pixel column a cube of
// [i0, i1) reads): [column_group_lo(i0), column_group_hi(i1)), inside [0, W) (W % 4 == 0).
constexpr int column_group_lo(int i0) { return i0 < 0 ? 0 : i0 & ~3; }
template <int W>
constexpr int column_group_hi(int i1) {
  const int e = (i1 + 4) & ~3;
  return e > W ? W : e;
}
static_assert(column_group_lo(5) == 4 && column_group_hi<32>(7) == 8 && column_group_hi<32>(8) == 12 &&
              column_group_hi<32>(31) == 32, "groups of four columns around [i0, i1]");

template <int W, int H>
void window_sums(const float* a, const float* b, float fx, float fy, int i0, int i1, int j0, int j1, double& sum_gg,
                 double& sum_ge) {
  sum_gg = 0.0;
  sum_ge = 0.0;
  if (j1 <= j0 || i1 <= i0) return;
  // Columns [c_lo, c_hi) hold every column an unmasked lane reads (i0 .. i1); the masked
  // lanes read at most four columns past c_hi, set to zero (x offsets: finite values).
  const size_t c_lo = static_cast<size_t>(column_group_lo(i0)), c_hi = static_cast<size_t>(column_group_hi<W>(i1));
  PaddedRow<W> s_a, e_a, s_b, e_b, xs;
  const v4f zero4 = {};
  for (PaddedRow<W>* r : {&s_a, &e_a, &s_b, &e_b}) __builtin_memcpy(r->data() + c_hi, &zero4, sizeof zero4);
  {
    const v4f lane_f = {0.5f, 1.5f, 2.5f, 3.5f};
    for (size_t i = c_lo; i < c_hi + 4; i += 4) {
      // (i + l) + 0.5 - fx lane by lane: i + l + 0.5 is exact in float, as it was per column.
      const v4f x = (static_cast<float>(i) + lane_f) - fx;
      __builtin_memcpy(&xs[i], &x, sizeof x);
    }
  }
  PaddedRow<W>* s_top = &s_a;  // the two rows of the band, swapped by pointer
  PaddedRow<W>* e_top = &e_a;
  PaddedRow<W>* s_bot = &s_b;
  PaddedRow<W>* e_bot = &e_b;
  auto load = [&](int j, PaddedRow<W>& sr, PaddedRow<W>& er) {
    const float* ar = a + j * W;
    const float* br = b + j * W;
    for (size_t i = c_lo; i < c_hi; i += 4) {
      const v4f av = load4(ar + i), bv = load4(br + i);
      const v4f sv = av + bv, ev = bv - av;
      __builtin_memcpy(&sr[i], &sv, sizeof sv);
      __builtin_memcpy(&er[i], &ev, sizeof ev);
    }
  };
  const v4i lane = {0, 1, 2, 3};
  const v4f quarter = {0.25f, 0.25f, 0.25f, 0.25f};
  load(j0, *s_top, *e_top);
  for (int j = j0; j < j1; ++j) {
    load(j + 1, *s_bot, *e_bot);
    const float* st = s_top->data();
    const float* et_ = e_top->data();
    const float* sb = s_bot->data();
    const float* eb = e_bot->data();
    const float yc = static_cast<float>(j) + 0.5f - fy;
    const v4f y = {yc, yc, yc, yc};
    v4f row_gg = {}, row_ge = {};
    for (int i = i0; i < i1; i += 4) {
      const size_t u = static_cast<size_t>(i);
      const v4i in = (lane + i) < i1;
      const v4f st0 = load4(st + u), st1 = load4(st + u + 1);
      const v4f sb0 = load4(sb + u), sb1 = load4(sb + u + 1);
      const v4f ex = quarter * ((st1 - st0) + (sb1 - sb0));
      const v4f ey = quarter * ((sb0 - st0) + (sb1 - st1));
      const v4f et = quarter * ((load4(et_ + u) + load4(et_ + u + 1)) + (load4(eb + u) + load4(eb + u + 1)));
      const v4f g = load4(&xs[u]) * ex + y * ey;
      row_gg += reinterpret_cast<v4f>(in & reinterpret_cast<v4i>(g * g));
      row_ge += reinterpret_cast<v4f>(in & reinterpret_cast<v4i>(g * et));
    }
    sum_gg += static_cast<double>((row_gg[0] + row_gg[1]) + (row_gg[2] + row_gg[3]));
    sum_ge += static_cast<double>((row_ge[0] + row_ge[1]) + (row_ge[2] + row_ge[3]));
    std::swap(s_top, s_bot);
    std::swap(e_top, e_bot);
  }
}

// prev warped by the expansion s about (fx, fy): out(p) = prev(f + (p - f) / s), bilinear,
// clamped at the border, for columns [i0, i1] and rows [j0, j1] (inclusive). The sample
// positions are separable: computed once per column and once per row; each output row is
// first interpolated between its two source rows over the whole width (vectorised), then
// along the row.
template <int N>
void sample_position(float c, float inv_scale, int i, int& k, float& frac) {
  float x = c + (static_cast<float>(i) - c) * inv_scale;
  x = x < 0.0f ? 0.0f : (x > static_cast<float>(N - 1) ? static_cast<float>(N - 1) : x);
  k = static_cast<int>(x);
  if (k > N - 2) k = N - 2;
  frac = x - static_cast<float>(k);
}

// o[x] = sum_t tw[t][x] v[x + t] for the columns [c_lo, c_hi), four at a time.
template <int W, int NT>
void tap_row(const float* v, const std::array<std::array<float, W>, 4>& tw, float* o, size_t c_lo, size_t c_hi) {
  for (size_t c = c_lo; c < c_hi; c += 4) {
    v4f acc = load4(&tw[0][c]) * load4(v + c);
#pragma GCC unroll 4
    for (size_t t = 1; t < static_cast<size_t>(NT); ++t) acc += load4(&tw[t][c]) * load4(v + c + t);
    __builtin_memcpy(o + c, &acc, sizeof acc);
  }
}

template <int W, int H>
void warp_expand(const std::array<float, static_cast<size_t>(W * H)>& prev, float s, float fx, float fy, int i0, int i1, int j0, int j1,
                 std::array<float, static_cast<size_t>(W * H)>& out) {
  std::array<int, W> x0{};
  std::array<float, W> wx{};
  const float inv = 1.0f / s;
  int dmin = 0, dmax = 0;  // range of x0[i] - i
  for (int i = i0; i <= i1; ++i) {
    sample_position<W>(fx, inv, i, x0[static_cast<size_t>(i)], wx[static_cast<size_t>(i)]);
    const int d = x0[static_cast<size_t>(i)] - i;
    dmin = i == i0 || d < dmin ? d : dmin;
    dmax = i == i0 || d > dmax ? d : dmax;
  }
  // The interpolation along a row as a few taps at fixed offsets from each column (an
  // expansion near 1 moves samples by at most a pixel or two): per tap a weight row, zero
  // outside the window, so a row is a handful of 4-lane multiply-adds over the whole width.
  constexpr int kPad = 4, kMaxTaps = 4;
  const int taps = dmax - dmin + 2;
  const bool tapped = taps <= kMaxTaps && dmin >= -kPad && dmax + 1 <= kPad;
  std::array<std::array<float, W>, kMaxTaps> tw{};
  if (tapped) {
    for (int i = i0; i <= i1; ++i) {
      const size_t u = static_cast<size_t>(i);
      const size_t t = static_cast<size_t>(x0[u] - i - dmin);
      tw[t][u] += 1.0f - wx[u];
      tw[t + 1][u] += wx[u];
    }
  }
  // Only the groups of four columns that window_sums reads ([c_lo, c_hi), the rest of a row
  // stays unwritten); the taps reach at most kPad columns either side of them.
  const size_t c_lo = static_cast<size_t>(column_group_lo(i0)), c_hi = static_cast<size_t>(column_group_hi<W>(i1));
  const size_t v_lo = tapped && c_lo > static_cast<size_t>(kPad) ? c_lo - kPad : 0;
  const size_t v_hi = tapped && c_hi + kPad < static_cast<size_t>(W) ? c_hi + kPad : static_cast<size_t>(W);
  std::array<float, static_cast<size_t>(W + 2 * kPad)> vp{};
  float* v = vp.data() + kPad;
  for (int j = j0; j <= j1; ++j) {
    int y0 = 0;
    float wy = 0.0f;
    sample_position<H>(fy, inv, j, y0, wy);
    const float* r0 = prev.data() + y0 * W;
    const float* r1 = r0 + W;
    for (size_t x = v_lo; x < v_hi; x += 4) {  // groups of four (v_lo, v_hi, W: multiples of 4)
      const v4f top = load4(r0 + x);
      const v4f vx = top + wy * (load4(r1 + x) - top);
      __builtin_memcpy(v + x, &vx, sizeof vx);
    }
    float* o = out.data() + j * W;
    if (tapped) {
      if (taps == 2) tap_row<W, 2>(v + dmin, tw, o, c_lo, c_hi);
      else if (taps == 3) tap_row<W, 3>(v + dmin, tw, o, c_lo, c_hi);
      else tap_row<W, 4>(v + dmin, tw, o, c_lo, c_hi);
      continue;
    }
    for (int i = i0; i <= i1; ++i) {
      const size_t k = static_cast<size_t>(x0[static_cast<size_t>(i)]);
      o[i] = v[k] + wx[static_cast<size_t>(i)] * (v[k + 1] - v[k]);
    }
  }
}

// Expansion s from the cube estimate of C (C = 2 (s - 1) / (s + 1)); 0 when |C| >= 2.
constexpr double scale_of(double c) { return (c > -2.0 && c < 2.0) ? (2.0 + c) / (2.0 - c) : 0.0; }

// First cube index whose centre i + 0.5 is >= lo: ceil(lo - 0.5), at least 0; and one past
// the last whose centre is <= hi: floor(hi - 0.5) + 1, at most n_cubes.
constexpr int first_cube(float lo) {
  const float v = lo - 0.5f;
  if (!(v > 0.0f)) return 0;
  if (v > 1e6f) return 1 << 20;
  const int k = static_cast<int>(v);
  return static_cast<float>(k) < v ? k + 1 : k;
}
constexpr int end_cube(float hi, int n_cubes) {
  const float v = hi - 0.5f;
  if (!(v >= 0.0f)) return 0;
  if (v >= static_cast<float>(n_cubes - 1)) return n_cubes;
  return static_cast<int>(v) + 1;
}

}  // namespace

template <int W, int H>
TtcFit fit_ttc(const Frame<W, H>& prev, const Frame<W, H>& cur, const TtcParams& p) {
  TtcFit out;
  if (!distance_informative(prev) || !distance_informative(cur)) return out;

  constexpr float kCx = 0.5f * static_cast<float>(W - 1);
  constexpr float kCy = 0.5f * static_cast<float>(H - 1);
  // The cube with corners (i, j) and (i + 1, j + 1) has its centre at (i + 0.5, j + 0.5) in
  // pixel coordinates; the FOE is given in the same coordinates.
  const float fx = std::isfinite(p.foe_x) ? p.foe_x : kCx;
  const float fy = std::isfinite(p.foe_y) ? p.foe_y : kCy;
  if (!(fx > -static_cast<float>(W)) || !(fx < 2.0f * static_cast<float>(W)) || !(fy > -static_cast<float>(H)) ||
      !(fy < 2.0f * static_cast<float>(H)))
    return out;  // FOE far outside the image: no expansion to see
  const bool full = !(p.x_min > -0.5f) && !(p.x_max < static_cast<float>(W) - 0.5f) && !(p.y_min > -0.5f) &&
                    !(p.y_max < static_cast<float>(H) - 0.5f);
  const bool centred = !std::isfinite(p.foe_x) && !std::isfinite(p.foe_y);
  // Cube index ranges from the window (cube centre in pixel coordinates is i + 0.5).
  const int i0 = first_cube(p.x_min), i1 = end_cube(p.x_max, W - 1);
  const int j0 = first_cube(p.y_min), j1 = end_cube(p.y_max, H - 1);
  const int cubes = (i1 > i0 && j1 > j0) ? (i1 - i0) * (j1 - j0) : 0;
  if (cubes < p.min_cubes) return out;

  double gg = 0.0;
  double ge = 0.0;
  // The frames' rows as floats, converted once for the first sums and every refinement (rows
  // of prev outside the window as the warp first reads them).
  std::array<float, static_cast<size_t>(W * H)> prev_f, cur_f;
  int pr_lo = j0, pr_hi = j1;  // rows of prev_f converted
  if (!(full && centred) || p.refine > 0) {
    float_rows(prev, j0, j1, prev_f);
    float_rows(cur, j0, j1, cur_f);
  }
  if (full && centred) {
    int64_t igg = 0;
    int64_t ige = 0;
    integer_sums(prev, cur, igg, ige);
    gg = static_cast<double>(igg) / 64.0;  // g = 8 G, et = 4 Et
    ge = static_cast<double>(ige) / 32.0;
  } else {
    window_sums<W, H>(prev_f.data(), cur_f.data(), fx, fy, i0, i1, j0, j1, gg, ge);
  }
  if (!(gg >= static_cast<double>(p.min_mean_g2) * cubes) || !(gg > 0.0)) return out;
  double s = scale_of(-ge / gg);
  double last_gg = gg;

  std::array<float, static_cast<size_t>(W * H)> warped;
  for (int it = 0; it < p.refine && s > 0.5 && s < 2.0; ++it) {
    {
      // The warp reads rows y0(j0) .. y0(j1) + 1 of prev (y0 grows with j).
      int y_lo = 0, y_hi = 0;
      float frac = 0.0f;
      sample_position<H>(fy, 1.0f / static_cast<float>(s), j0, y_lo, frac);
      sample_position<H>(fy, 1.0f / static_cast<float>(s), j1, y_hi, frac);
      ++y_hi;
      if (y_lo < pr_lo) {
        float_rows(prev, y_lo, pr_lo - 1, prev_f);
        pr_lo = y_lo;
      }
      if (y_hi > pr_hi) {
        float_rows(prev, pr_hi + 1, y_hi, prev_f);
        pr_hi = y_hi;
      }
    }
    warp_expand<W, H>(prev_f, static_cast<float>(s), fx, fy, i0, i1, j0, j1, warped);
    double fgg = 0.0;
    double fge = 0.0;
    window_sums<W, H>(warped.data(), cur_f.data(), fx, fy, i0, i1, j0, j1, fgg, fge);
    if (!(fgg > 0.0)) break;
    const double step = scale_of(-fge / fgg);
    s *= step;
    last_gg = fgg;
    if (std::fabs(step - 1.0) < static_cast<double>(p.refine_tol)) break;
  }
  if (!(s > 0.0) || !std::isfinite(s)) return out;
  out.scale = static_cast<float>(s);
  out.sum_g2 = static_cast<float>(last_gg);
  out.cubes = cubes;
  out.valid = true;
  return out;
}

template <int W, int H>
DistanceMeasure measure_ttc(const Frame<W, H>& prev, const Frame<W, H>& cur, float dt_s, const TtcParams& p) {
  DistanceMeasure out;
  if (!(dt_s > 0.0f) || !std::isfinite(dt_s)) return out;
  const TtcFit f = fit_ttc(prev, cur, p);
  if (!f.valid) return out;
  const double s = static_cast<double>(f.scale);
  if (!(s > 1.0)) return out;  // not expanding: no contact ahead
  const double tau_s = static_cast<double>(dt_s) / (s - 1.0);
  if (!(tau_s > 0.0) || tau_s > static_cast<double>(p.max_tau_s)) return out;
  out.value = static_cast<float>(tau_s);
  out.valid = true;
  return out;
}

#define LRNAV_INSTANTIATE_TTC(W, H)                                                                            \
  template TtcFit fit_ttc<W, H>(const Frame<W, H>&, const Frame<W, H>&, const TtcParams&);                     \
  template DistanceMeasure measure_ttc<W, H>(const Frame<W, H>&, const Frame<W, H>&, float, const TtcParams&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE_TTC)
#undef LRNAV_INSTANTIATE_TTC

}  // namespace lrnav
