// SPDX-License-Identifier: MIT
#include "core/corridor_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "core/frame_sizes.h"

namespace lrnav {
namespace {

bool params_ok(const GeometryParams& p) {
  auto nonneg = [](float v) { return std::isfinite(v) && v >= 0.0f; };
  return nonneg(p.w_lights) && nonneg(p.w_entropy) && nonneg(p.w_symmetry) && nonneg(p.w_structure) &&
         nonneg(p.w_homogeneity) && nonneg(p.w_bottom) && std::isfinite(p.horizon_row) && p.horizon_row < 23.0f &&
         nonneg(p.min_step) && nonneg(p.min_slope) && nonneg(p.vp_search_px) && p.vp_search_px <= 16.0f && std::isfinite(p.eta) && p.eta > 0.0f && p.min_points >= 2 && p.min_span >= 1;
}

// Distance of the origin from the floor line through a and b.
float origin_distance(FloorPoint a, FloorPoint b) {
  const float dx = b.x - a.x, dz = b.z - a.z;
  const float len = std::sqrt(dx * dx + dz * dz);
  if (!(len > 1e-6f)) return -1.0f;
  return std::fabs(dx * (-a.z) - dz * (-a.x)) / len;
}

// The boundary points for the split search with a known horizon row y_v (step 3), as SSE2 /
// NEON-sized vectors (GCC vector extensions; no intrinsics): x, y - y_v, and which wall each
// point's segment slope allows (falling: left of the split, rising: right of it).
using v4f = float __attribute__((vector_size(16)));
using v4i = int32_t __attribute__((vector_size(16)));

// The split search's sums over the falling points before index i (prefix) and the rising
// points from index i on (suffix) of count, x, x^2, y - y_v, x (y - y_v), (y - y_v)^2; the
// points are in increasing x, so a split's left side is a prefix and its right side a suffix.
// Every value is a multiple of a quarter pixel (squared) below 2^20: the sums are exact.
struct SideSums {
  double c, x, xx, y, xy, yy;
};
constexpr SideSums kNoSums = {0, 0, 0, 0, 0, 0};

constexpr float kTau2 = 1.5f * 1.5f;  // squared residual of an outlier (1.5 px)
constexpr double kExactRss = kTau2 - 1e-3;  // below it no residual of a side can exceed 1.5 px

// The boundary points as the split search sees them: x, y - y_v, and which wall each point's
// segment slope allows (falling: left of the split, rising: right of it).
template <int W>
struct SplitPoints {
  std::array<float, W> x, dy;  // entries 0 .. n-1 written
  std::array<bool, W> fall, rise;
  int n = 0;
};

// One side of a split: the slope of its line through (x_v, y_v) and its robust cost
// sum min(r^2, 1.5^2) after the two passes (pass 0: least squares on all its points; pass 1:
// again without the points more than 1.5 px off, which cost 1.5^2).
struct SideFit {
  double cost = 0;
  float a = 0;
  bool exact = false;  // pass 0 alone decides: no point is dropped, cost = rss
};

// Least squares through (x0, y_v) from a side's sums: slope and residual sum of squares,
//   a = S_dxdy / S_dxdx,  rss = S_dydy - a S_dxdy,
//   S_dxdx = S_xx - 2 x0 S_x + x0^2 S_c,  S_dxdy = S_xy - x0 S_y  (dx = x - x0).
// false when the side has fewer than two points (no fit).
bool side_least_squares(const SideSums& S, double x0, double& a, double& rss) {
  const double sxx = S.xx - 2.0 * x0 * S.x + x0 * x0 * S.c;
  if (S.c < 2 || !(sxx >= 1e-9)) return false;
  const double sxy = S.xy - x0 * S.y;
  a = sxy / sxx;
  if (!std::isfinite(static_cast<float>(a))) return false;
  rss = std::max(0.0, S.yy - a * sxy);
  return true;
}

// Pass 0 in closed form. When rss <= 1.5^2 - 1e-3 no residual can exceed 1.5 px: pass 1
// keeps every point and refits the same line, and the side's cost is rss (exact). Otherwise
// the cost is at least 1.5^2 - 1e-3 (rss itself, or 1.5^2 for a dropped point), the lower
// bound returned until side_passes() computes it.
bool side_pass0(const SideSums& S, float xv, SideFit& f) {
  double a = 0, rss = 0;
  if (!side_least_squares(S, xv, a, rss)) return false;
  f.a = static_cast<float>(a);
  f.exact = rss <= kExactRss;
  f.cost = f.exact ? rss : kExactRss;
  return true;
}

// The two passes point by point for a side whose pass 0 (f from side_pass0) was not exact:
// residuals with the float slope as before (the same points dropped), pass 1's sums are the
// side's sums without the dropped points. With mark, every kept point i gets mark[i] = value.
template <int W>
bool side_passes(const SideSums& S, const SplitPoints<W>& q, int i0, int i1, bool left, float xv, SideFit& f,
                 int8_t* mark = nullptr, int8_t value = 0) {
  const float a0 = f.a;
  auto kept = [&](size_t u) {
    const float r = q.dy[u] - a0 * (q.x[u] - xv);
    return r * r <= kTau2;
  };
  SideSums k = S;
  int dropped = 0;
  for (int i = i0; i < i1; ++i) {
    const size_t u = static_cast<size_t>(i);
    if (!(left ? q.fall[u] : q.rise[u])) continue;
    if (kept(u)) {
      if (mark != nullptr) mark[u] = value;
      continue;
    }
    ++dropped;
    const double x = q.x[u], y = q.dy[u];
    k.c -= 1;
    k.x -= x;
    k.xx -= x * x;
    k.y -= y;
    k.xy -= x * y;
    k.yy -= y * y;
  }
  double a = 0, rss = 0;
  if (!side_least_squares(k, xv, a, rss)) return false;
  f.a = static_cast<float>(a);
  f.exact = false;
  f.cost = static_cast<double>(kTau2) * static_cast<double>(dropped);
  if (dropped == 0 || rss <= kExactRss) {
    f.cost += rss;  // no kept point is more than 1.5 px off the refit
    return true;
  }
  for (int i = i0; i < i1; ++i) {  // rare: a kept point may be more than 1.5 px off the refit
    const size_t u = static_cast<size_t>(i);
    if (!(left ? q.fall[u] : q.rise[u]) || !kept(u)) continue;
    const double r = static_cast<double>(q.dy[u]) - a * (static_cast<double>(q.x[u]) - xv);
    f.cost += std::min(r * r, static_cast<double>(kTau2));
  }
  return true;
}

using v8s = int16_t __attribute__((vector_size(16)));
using v16u8 = uint8_t __attribute__((vector_size(16)));

// Eight grey levels as 16-bit lanes (an 8-byte load, interleaved with zeros).
v8s widen8(const uint8_t* p) {
  v16u8 b = {};
  __builtin_memcpy(&b, p, 8);
  const v16u8 z = {};
  return reinterpret_cast<v8s>(__builtin_shufflevector(b, z, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23));
}
// Eight non-negative 16-bit lanes as two float vectors (zero-extended to 32 bits, converted).
void to_float(v8s g, v4f& lo, v4f& hi) {
  const v8s z = {};
  lo = __builtin_convertvector(reinterpret_cast<v4i>(__builtin_shufflevector(g, z, 0, 8, 1, 9, 2, 10, 3, 11)), v4f);
  hi = __builtin_convertvector(reinterpret_cast<v4i>(__builtin_shufflevector(g, z, 4, 12, 5, 13, 6, 14, 7, 15)), v4f);
}
bool simd_any(v4i m) {
  using v2u64 = uint64_t __attribute__((vector_size(16)));
  const v2u64 q = reinterpret_cast<v2u64>(m);
  return (q[0] | q[1]) != 0;
}
v4f masked(v4i m, v4f v) { return reinterpret_cast<v4f>(m & reinterpret_cast<v4i>(v)); }

// One wall's candidate points (falling ones for the left side, rising ones for the right) in
// increasing x, compacted: a split's left side is a prefix of the falling points, its right
// side a suffix of the rising ones. Padded with zeros to whole vectors.
template <int W>
struct WallPoints {
  std::array<float, W + 4> x, dy;
  int n = 0;
};

// side_passes() in vectors over the side's points [s, e) of its wall (the same residuals, so
// the same points dropped; the dropped points' sums are exact in float).
template <int W>
bool side_passes_v(const SideSums& S, const WallPoints<W>& q, int s, int e, float xv, SideFit& f) {
  const float a0 = f.a;
  const v4f vxv = v4f{} + xv, va = v4f{} + a0, tau2 = v4f{} + kTau2, one = v4f{} + 1.0f;
  const v4i lane = {0, 1, 2, 3};
  v4f dc = {}, dx1 = {}, dxx = {}, dy1 = {}, dxy = {}, dyy = {};
  bool any_drop = false;
  for (int b = s & ~3; b < e; b += 4) {
    v4f x, y;
    __builtin_memcpy(&x, &q.x[static_cast<size_t>(b)], sizeof x);
    __builtin_memcpy(&y, &q.dy[static_cast<size_t>(b)], sizeof y);
    const v4f r = y - va * (x - vxv);
    const v4i idx = lane + b;
    const v4i drop = (r * r > tau2) & (idx >= s) & (idx < e);
    if (!simd_any(drop)) continue;
    any_drop = true;
    dc += masked(drop, one);
    dx1 += masked(drop, x);
    dxx += masked(drop, x * x);
    dy1 += masked(drop, y);
    dxy += masked(drop, x * y);
    dyy += masked(drop, y * y);
  }
  if (!any_drop) {
    double a = 0, rss = 0;
    if (!side_least_squares(S, xv, a, rss)) return false;
    f.a = static_cast<float>(a);
    f.exact = false;
    f.cost = rss;
    return true;
  }
  auto sum = [](v4f v) { return static_cast<double>((v[0] + v[1]) + (v[2] + v[3])); };
  const double dropped = sum(dc);
  const SideSums k = {S.c - dropped, S.x - sum(dx1), S.xx - sum(dxx), S.y - sum(dy1), S.xy - sum(dxy), S.yy - sum(dyy)};
  double a = 0, rss = 0;
  if (!side_least_squares(k, xv, a, rss)) return false;
  f.a = static_cast<float>(a);
  f.exact = false;
  f.cost = static_cast<double>(kTau2) * dropped;
  if (rss <= kExactRss) {
    f.cost += rss;
    return true;
  }
  for (int i = s; i < e; ++i) {  // rare: a kept point may be more than 1.5 px off the refit
    const size_t u = static_cast<size_t>(i);
    const float r0 = q.dy[u] - a0 * (q.x[u] - xv);
    if (!(r0 * r0 <= kTau2)) continue;
    const double r = static_cast<double>(q.dy[u]) - a * (static_cast<double>(q.x[u]) - xv);
    f.cost += std::min(r * r, static_cast<double>(kTau2));
  }
  return true;
}
// Lane-wise square root, correctly rounded like std::sqrt (the vector instruction where the
// target has one: SSE sqrtps, AArch64 fsqrt; lane by lane otherwise, e.g. ARMv7 NEON).
v4f sqrt4(v4f v) {
#if defined(__SSE__)
  return __builtin_ia32_sqrtps(v);
#elif defined(__aarch64__)
  return __builtin_aarch64_sqrtv4sf(v);
#else
  for (int l = 0; l < 4; ++l) v[l] = std::sqrt(v[l]);
  return v;
#endif
}

}  // namespace

bool fit_lines_through_column(const float* x, const float* y, const int8_t* side, int n, float xv, bool fix_yv,
                              float& a_left, float& a_right, float& yv) {
  if (fix_yv) {
    // y_v given: each slope on its own, a = sum dx (y - y_v) / sum dx^2.
    double sl[2] = {0, 0}, sxx[2] = {0, 0};
    int cnt[2] = {0, 0};
    for (int i = 0; i < n; ++i) {
      if (side[i] == 0) continue;
      const int k = side[i] < 0 ? 0 : 1;
      const double dx = static_cast<double>(x[i] - xv);
      sl[k] += dx * static_cast<double>(y[i] - yv);
      sxx[k] += dx * dx;
      ++cnt[k];
    }
    if (cnt[0] < 2 || cnt[1] < 2 || sxx[0] < 1e-9 || sxx[1] < 1e-9) return false;
    a_left = static_cast<float>(sl[0] / sxx[0]);
    a_right = static_cast<float>(sl[1] / sxx[1]);
    return std::isfinite(a_left) && std::isfinite(a_right);
  }
  // Unknowns (a_L, a_R, y_v): residual y_i - a_side (x_i - xv) - y_v.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int nl = 0, nr = 0;
  for (int i = 0; i < n; ++i) {
    if (side[i] == 0) continue;
    const double dx = static_cast<double>(x[i] - xv);
    const Eigen::Vector3d row(side[i] < 0 ? dx : 0.0, side[i] > 0 ? dx : 0.0, 1.0);
    ata += row * row.transpose();
    atb += row * static_cast<double>(y[i]);
    (side[i] < 0 ? nl : nr) += 1;
  }
  if (nl < 2 || nr < 2) return false;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(ata);
  if (lu.rank() < 3) return false;
  const Eigen::Vector3d s = lu.solve(atb);
  if (!s.allFinite()) return false;
  a_left = static_cast<float>(s(0));
  a_right = static_cast<float>(s(1));
  yv = static_cast<float>(s(2));
  return true;
}

bool corridor_width_lateral(const BoundaryLine& left, const BoundaryLine& right, float vp_y,
                            const FloorHomography& floor, float& width_m, float& lateral_m) {
  if (!left.valid || !right.valid || !floor.valid) return false;
  std::array<float, 2> d{};
  const BoundaryLine* lines[2] = {&left, &right};
  for (int s = 0; s < 2; ++s) {
    const BoundaryLine& l = *lines[s];
    if (std::fabs(l.a) < 1e-4f) return false;
    const float v1 = 23.0f, v2 = vp_y + 0.5f * (23.0f - vp_y);
    FloorPoint p1, p2;
    if (!image_to_floor(floor, ImagePoint{(v1 - l.b) / l.a, v1}, p1) ||
        !image_to_floor(floor, ImagePoint{(v2 - l.b) / l.a, v2}, p2)) {
      return false;
    }
    d[static_cast<size_t>(s)] = origin_distance(p1, p2);
    if (d[static_cast<size_t>(s)] < 0.0f) return false;
  }
  width_m = d[0] + d[1];
  lateral_m = 0.5f * (d[0] - d[1]);
  return std::isfinite(width_m) && std::isfinite(lateral_m);
}

template <int W, int H>
Status corridor_geometry(const Frame<W, H>& f, const GeometryColumns& cols, const FloorHomography& floor,
                         const GeometryParams& p, CorridorGeometry& out) {
  out = CorridorGeometry{};
  if (!params_ok(p)) return Errc::invalid_argument;
  const float sx = 32.0f / static_cast<float>(W), sy = 24.0f / static_cast<float>(H);
  auto to32x = [&](float x) { return (x + 0.5f) * sx - 0.5f; };
  auto to32y = [&](float y) { return (y + 0.5f) * sy - 0.5f; };

  // 1. Orientation line.
  float wsum = 0.0f, csum = 0.0f;
  const ColumnEstimate* c[3] = {&cols.lights, &cols.entropy, &cols.symmetry};
  const float w[3] = {p.w_lights, p.w_entropy, p.w_symmetry};
  for (int i = 0; i < 3; ++i) {
    if (c[i]->valid && std::isfinite(c[i]->col) && w[i] > 0.0f) {
      wsum += w[i];
      csum += w[i] * c[i]->col;
    }
  }
  if (!(wsum > 0.0f)) return {};
  out.orientation_valid = true;
  out.orientation_col = csum / wsum;

  // 2. Boundary candidates below the horizon, in vectors across columns (GCC vector
  // extensions: SSE2 / NEON). First the smoothed gradient of every row in quarter grey levels
  // (g4 = gl + 2 gc + gr, exact in 16-bit lanes, 8 columns a vector; the row is padded with
  // its own end values, which gives 3 g0 + g1 at the borders) and its frame maximum. Then the
  // candidates from the bottom row up, 4 columns a vector: the sums of v and v^2 of the rows
  // below a candidate grow by one row a step (exact in float: at most 47 * 255^2 < 2^24) and
  // every score is the scalar formula's float operations lane by lane, so the scores and the
  // choice are the same as one candidate at a time; bottom-up, ties (>=) go to the upper row
  // as they did top-down with >.
  const float horizon32 = p.horizon_row < 0.0f ? 11.5f : p.horizon_row;
  const int y0 = std::max(0, static_cast<int>(std::floor((horizon32 + 0.5f) / sy - 0.5f)) + 1);
  if (y0 > H - 3) return {};
  static_assert(W % 8 == 0, "frame widths are multiples of 8");
  static_assert(32 * H == 24 * W, "sx == sy: the local slopes below rely on it");
  constexpr size_t kC8 = W / 8, kC4 = W / 4;
  std::array<std::array<float, W>, H> gq;  // 0.25 g4 (grey levels), rows y0 .. H-2 (written before read)
  v8s gmaxv = {};
  for (int y = y0; y < H - 1; ++y) {
    const uint8_t* r0 = f.row(y);
    const uint8_t* r1 = f.row(y + 1);
    std::array<int16_t, W + 2> dp;  // |I(x, y+1) - I(x, y)| at dp[x + 1], padded with the end values
    for (size_t q = 0; q < kC8; ++q) {
      v8s d = widen8(r1 + 8 * q) - widen8(r0 + 8 * q);
      d = d < 0 ? -d : d;
      __builtin_memcpy(&dp[1 + 8 * q], &d, sizeof d);
    }
    dp[0] = dp[1];
    dp[W + 1] = dp[W];
    float* gr = gq[static_cast<size_t>(y)].data();
    for (size_t q = 0; q < kC8; ++q) {
      v8s l, m, r;
      __builtin_memcpy(&l, &dp[8 * q], sizeof l);
      __builtin_memcpy(&m, &dp[8 * q + 1], sizeof m);
      __builtin_memcpy(&r, &dp[8 * q + 2], sizeof r);
      const v8s g = l + m + m + r;
      gmaxv = gmaxv > g ? gmaxv : g;
      v4f lo, hi;
      to_float(g, lo, hi);
      lo *= 0.25f;
      hi *= 0.25f;
      __builtin_memcpy(gr + 8 * q, &lo, sizeof lo);
      __builtin_memcpy(gr + 8 * q + 4, &hi, sizeof hi);
    }
  }
  int gmax4 = 0;
  for (int l = 0; l < 8; ++l) gmax4 = std::max(gmax4, static_cast<int>(gmaxv[l]));
  const float gmax = 0.25f * static_cast<float>(gmax4);
  if (!(gmax >= p.min_step)) return {};
  const float structure_den = std::min(gmax, p.structure_saturation);
  const float bottom_den = static_cast<float>(std::max(1, H - 2 - y0));
  std::array<v4f, kC4> s1, s2, best;
  std::array<v4i, kC4> brow;  // boundary between rows brow and brow + 1, or -1
  {
    const uint8_t* rl = f.row(H - 1);
    for (size_t q = 0; q < kC8; ++q) {
      v4f v[2];
      to_float(widen8(rl + 8 * q), v[0], v[1]);
      for (size_t h = 0; h < 2; ++h) {
        s1[2 * q + h] = v[h];
        s2[2 * q + h] = v[h] * v[h];
        best[2 * q + h] = v4f{} - 1.0f;
        brow[2 * q + h] = v4i{} - 1;
      }
    }
  }
  const v4f min_step = v4f{} + p.min_step, zero = {}, one = v4f{} + 1.0f;
  const v4f sden = v4f{} + structure_den, ws = v4f{} + p.w_structure, wh = v4f{} + p.w_homogeneity;
  for (int y = H - 2; y >= y0; --y) {
    const v4f n_rows = v4f{} + static_cast<float>(H - 1 - y);
    const v4f wb_bottom = v4f{} + p.w_bottom * (static_cast<float>(y - y0) / bottom_den);
    const v4i yy = v4i{} + y;
    const float* gr = gq[static_cast<size_t>(y)].data();
    const uint8_t* rn = f.row(y);  // joins the rows below for the candidate above
    for (size_t q = 0; q < kC4; ++q) {
      v4f gv;
      __builtin_memcpy(&gv, gr + 4 * q, sizeof gv);
      const v4i ok = gv >= min_step;
      if (simd_any(ok)) {
        const v4f m = s1[q] / n_rows, m2 = s2[q] / n_rows;
        v4f var = m2 - m * m;
        var = var > zero ? var : zero;
        const v4f sd = sqrt4(var);
        v4f hom = one - sd * (1.0f / 32.0f);
        hom = hom < zero ? zero : hom;
        hom = one < hom ? one : hom;
        v4f structure = gv / sden;
        structure = structure < one ? structure : one;
        const v4f phi = ws * structure + wh * hom + wb_bottom;
        const v4i win = ok & (phi >= best[q]);
        best[q] = win ? phi : best[q];
        brow[q] = win ? yy : brow[q];
      }
    }
    for (size_t q = 0; q < kC8; ++q) {
      v4f v[2];
      to_float(widen8(rn + 8 * q), v[0], v[1]);
      for (size_t h = 0; h < 2; ++h) {
        s1[2 * q + h] += v[h];
        s2[2 * q + h] += v[h] * v[h];
      }
    }
  }
  std::array<int, W> row;  // boundary between rows row[x] and row[x]+1, or -1
  for (size_t q = 0; q < kC4; ++q)
    for (int l = 0; l < 4; ++l) row[4 * q + static_cast<size_t>(l)] = brow[q][l];
  // Horizontal segments of at least l_h columns.
  const float diag = std::sqrt(static_cast<float>(W * W + H * H));
  const int lh = std::max(2, static_cast<int>(std::lround(std::log(p.eta * diag))));
  std::array<float, W> px{}, py{}, pslope{};
  int n = 0;
  for (int x = 0; x < W;) {
    if (row[static_cast<size_t>(x)] < 0) {
      ++x;
      continue;
    }
    int e = x + 1;
    while (e < W && row[static_cast<size_t>(e)] >= 0 &&
           std::abs(row[static_cast<size_t>(e)] - row[static_cast<size_t>(e - 1)]) <= 1) {
      ++e;
    }
    if (e - x >= lh) {
      const int first = n;
      for (int k = x; k < e; ++k) {
        px[static_cast<size_t>(n)] = to32x(static_cast<float>(k));
        py[static_cast<size_t>(n)] = to32y(static_cast<float>(row[static_cast<size_t>(k)]) + 0.5f);
        ++n;
      }
      // Local slope of each point: least squares over the points of its segment within
      // lh/2 columns (a segment may bend at the vanishing point, where both walls meet).
      // The points are consecutive columns: the window sums come from prefix sums of the
      // column and row offsets within the segment (exact integers), and the slope's numerator
      // and denominator, which do not change when x or y is shifted, are the same exact values
      // as in 32-pixel coordinates up to the factor sx^2 = sx sy (a power of two) that cancels.
      const int half = std::max(1, lh / 2);
      const int len = e - x;
      std::array<int32_t, W + 1> pc, pcc, pr, pcr;  // sums over the first t columns (t <= len written)
      pc[0] = pcc[0] = pr[0] = pcr[0] = 0;
      const int r_first = row[static_cast<size_t>(x)];
      for (int t = 0; t < len; ++t) {
        const int32_t X = t, Y = row[static_cast<size_t>(x + t)] - r_first;
        const size_t u = static_cast<size_t>(t);
        pc[u + 1] = pc[u] + X;
        pcc[u + 1] = pcc[u] + X * X;
        pr[u + 1] = pr[u] + Y;
        pcr[u + 1] = pcr[u] + X * Y;
      }
      for (int t = 0; t < len; ++t) {
        const size_t a = static_cast<size_t>(std::max(0, t - half)), b = static_cast<size_t>(std::min(len - 1, t + half) + 1);
        const int32_t cnt = static_cast<int32_t>(b - a);
        const int32_t sx1 = pc[b] - pc[a], sy1 = pr[b] - pr[a];
        const int32_t dd = cnt * (pcc[b] - pcc[a]) - sx1 * sx1;
        const int32_t num = cnt * (pcr[b] - pcr[a]) - sx1 * sy1;
        pslope[static_cast<size_t>(first + t)] = dd > 0 ? static_cast<float>(num) / static_cast<float>(dd) : 0.0f;
      }
    }
    x = e;
  }
  out.n_boundary = n;

  // 3. Lines through one point of the orientation line. A point belongs to the side of x_v
  // it lies on when its segment slopes the way that side's wall does (falling to the left,
  // rising to the right, at least min_slope); horizontal segments (the end wall, floor tiles)
  // belong to neither. x_v is searched within vp_search_px of the orientation line for the
  // smallest robust cost sum min(r^2, 1.5^2) (points on no side count 1.5^2).
  std::array<int8_t, W> side{};
  auto assign = [&](float xv_try) {
    for (int i = 0; i < n; ++i) {
      const float X = px[static_cast<size_t>(i)], sl = pslope[static_cast<size_t>(i)];
      int8_t sd = 0;
      if (X < xv_try - 0.5f && sl <= -p.min_slope) sd = -1;
      if (X > xv_try + 0.5f && sl >= p.min_slope) sd = 1;
      side[static_cast<size_t>(i)] = sd;
    }
  };
  auto fit = [&](float xv_try, float& al_o, float& ar_o, float& yv_o) -> float {
    assign(xv_try);
    float cost = 0.0f;
    for (int pass = 0; pass < 2; ++pass) {
      if (p.vp_on_horizon) yv_o = horizon32;
      if (!fit_lines_through_column(px.data(), py.data(), side.data(), n, xv_try, p.vp_on_horizon, al_o, ar_o, yv_o)) {
        return -1.0f;
      }
      cost = 0.0f;
      for (int i = 0; i < n; ++i) {
        const int8_t sd = side[static_cast<size_t>(i)];
        if (sd == 0) {
          cost += kTau2;
          continue;
        }
        const float r = py[static_cast<size_t>(i)] - ((sd < 0 ? al_o : ar_o) * (px[static_cast<size_t>(i)] - xv_try) + yv_o);
        cost += std::min(r * r, kTau2);
        if (pass == 0 && r * r > kTau2) side[static_cast<size_t>(i)] = 0;
      }
    }
    return cost;
  };
  float best_cost = -1.0f, xv = out.orientation_col, al = 0, ar = 0, yv = 0;
  int best_k = 0;
  const int steps = static_cast<int>(std::lround(p.vp_search_px / 0.25f));
  // With a known horizon (the default) a split's cost is that of its two sides, each fitted
  // on its own through (x_v, y_v) (side_pass0, side_passes), plus 1.5^2 for every point on no
  // side: the same two-pass fit as fit(), from prefix sums (closed form) where no residual
  // can exceed 1.5 px and point by point over one side's points otherwise. A split whose
  // lower bound (points on no side; sides from pass 0) already costs more than the best so
  // far is skipped: the same choice as evaluating all.
  constexpr int kMaxSteps = 64;  // vp_search_px <= 16 (params_ok)
  // Per split: how many falling points are left of it, how many rising ones right of it.
  std::array<int16_t, 2 * kMaxSteps + 1> split_left, split_right;  // entries 0 .. 2 steps written
  std::array<SideSums, W + 1> fall_before, rise_from;  // sums of the first / last m points of a wall
  SplitPoints<W> sp;
  WallPoints<W> fall_pts, rise_pts;
  if (p.vp_on_horizon) {
    sp.n = n;
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      sp.x[u] = px[u];
      sp.dy[u] = py[u] - horizon32;
      sp.fall[u] = pslope[u] <= -p.min_slope;
      sp.rise[u] = pslope[u] >= p.min_slope;
      if (sp.fall[u]) {
        fall_pts.x[static_cast<size_t>(fall_pts.n)] = sp.x[u];
        fall_pts.dy[static_cast<size_t>(fall_pts.n++)] = sp.dy[u];
      }
      if (sp.rise[u]) {
        rise_pts.x[static_cast<size_t>(rise_pts.n)] = sp.x[u];
        rise_pts.dy[static_cast<size_t>(rise_pts.n++)] = sp.dy[u];
      }
    }
    for (int l = 0; l < 4; ++l) {
      fall_pts.x[static_cast<size_t>(fall_pts.n + l)] = fall_pts.dy[static_cast<size_t>(fall_pts.n + l)] = 0.0f;
      rise_pts.x[static_cast<size_t>(rise_pts.n + l)] = rise_pts.dy[static_cast<size_t>(rise_pts.n + l)] = 0.0f;
    }
    // Sums over the first m falling points and over the last m rising points (m = 0 ..).
    auto add = [](SideSums t, float xf, float yf) {
      const double x = xf, y = yf;
      return SideSums{t.c + 1, t.x + x, t.xx + x * x, t.y + y, t.xy + x * y, t.yy + y * y};
    };
    fall_before[0] = kNoSums;
    for (int m = 0; m < fall_pts.n; ++m) {
      const size_t u = static_cast<size_t>(m);
      fall_before[u + 1] = add(fall_before[u], fall_pts.x[u], fall_pts.dy[u]);
    }
    rise_from[0] = kNoSums;
    for (int m = 0; m < rise_pts.n; ++m) {
      const size_t u = static_cast<size_t>(m), v = static_cast<size_t>(rise_pts.n - 1 - m);
      rise_from[u + 1] = add(rise_from[u], rise_pts.x[v], rise_pts.dy[v]);
    }
    // Per split: the falling points left of x_v - 0.5 (a prefix of them) and the rising ones
    // right of x_v + 0.5 (a suffix); splits in increasing x, so both counts only move one way.
    int nl = 0, not_right = 0;
    for (int k = -steps; k <= steps; ++k) {
      const float xt = out.orientation_col + 0.25f * static_cast<float>(k);
      const float lo = xt - 0.5f, hi = xt + 0.5f;
      while (nl < fall_pts.n && fall_pts.x[static_cast<size_t>(nl)] < lo) ++nl;
      while (not_right < rise_pts.n && !(rise_pts.x[static_cast<size_t>(not_right)] > hi)) ++not_right;
      split_left[static_cast<size_t>(k + steps)] = static_cast<int16_t>(nl);
      split_right[static_cast<size_t>(k + steps)] = static_cast<int16_t>(rise_pts.n - not_right);
    }
  }
  float skip_at = std::numeric_limits<float>::infinity();
  auto try_split = [&](int k) {
    const float xt = out.orientation_col + 0.25f * static_cast<float>(k);
    float a1 = 0, a2 = 0, y1 = 0;
    float cost = 0.0f;
    if (p.vp_on_horizon) {
      const size_t sk = static_cast<size_t>(k + steps);
      const SideSums& L = fall_before[static_cast<size_t>(split_left[sk])];
      const SideSums& R = rise_from[static_cast<size_t>(split_right[sk])];
      const double none = kTau2 * (static_cast<double>(n) - L.c - R.c);
      // A split wins only with cost < best - 1e-4; skipped when its lower bound is >= best
      // (1e-4 of margin for the float of the double sums).
      auto cannot_win = [&](double lower) { return static_cast<float>(lower) >= skip_at; };
      if (cannot_win(none)) return;
      SideFit fl_fit, fr_fit;
      if (!side_pass0(L, xt, fl_fit) || !side_pass0(R, xt, fr_fit)) return;
      if (!fl_fit.exact || !fr_fit.exact) {
        if (cannot_win(none + fl_fit.cost + fr_fit.cost)) return;
        const int cl = split_left[sk], cr = split_right[sk];
        if (!fl_fit.exact && !side_passes_v(L, fall_pts, 0, cl, xt, fl_fit)) return;
        if (!fr_fit.exact && !side_passes_v(R, rise_pts, rise_pts.n - cr, rise_pts.n, xt, fr_fit)) return;
      }
      cost = static_cast<float>(none + fl_fit.cost + fr_fit.cost);
      a1 = fl_fit.a;
      a2 = fr_fit.a;
    } else {
      cost = fit(xt, a1, a2, y1);
    }
    if (cost < 0.0f) return;
    // Ties (equal cost) go to the split nearest the orientation line.
    if (best_cost < 0.0f || cost < best_cost - 1e-4f) {
      best_cost = cost;
      skip_at = cost;
      best_k = k;
      xv = xt;
      al = a1;
      ar = a2;
      yv = y1;
    }
  };
  // Coarse to fine: every second split (0.5 px) nearest first (0, -2, +2, -4, ...: ties go to
  // the nearest), then the two beside the best (docs/algorithms/geometry.md).
  for (int j = 0; j <= steps; ++j) {
    const int m = (j & 1) != 0 ? -((j + 1) >> 1) : (j >> 1);
    if (2 * m >= -steps && 2 * m <= steps) try_split(2 * m);
  }
  {
    const int kc = best_k;
    for (int k : {kc - 1, kc + 1})
      if (k >= -steps && k <= steps) try_split(k);
  }
  auto side_ok = [&](int sd) {
    int cnt = 0;
    float lo = 1e9f, hi = -1e9f;
    for (int i = 0; i < n; ++i) {
      if (side[static_cast<size_t>(i)] != sd) continue;
      ++cnt;
      lo = std::min(lo, px[static_cast<size_t>(i)]);
      hi = std::max(hi, px[static_cast<size_t>(i)]);
    }
    return cnt >= p.min_points && hi - lo + 1.0f >= static_cast<float>(p.min_span);
  };
  if (best_cost >= 0.0f) {
    if (p.vp_on_horizon) {
      // The best split's sides: its points kept by pass 0 (al, ar are its final slopes).
      const size_t bk = static_cast<size_t>(best_k + steps);
      const SideSums& L = fall_before[static_cast<size_t>(split_left[bk])];
      const SideSums& R = rise_from[static_cast<size_t>(split_right[bk])];
      int fl = 0, fr = 0;  // the point indices: left side before fl, right side from fr
      while (fl < n && px[static_cast<size_t>(fl)] < xv - 0.5f) ++fl;
      fr = fl;
      while (fr < n && !(px[static_cast<size_t>(fr)] > xv + 0.5f)) ++fr;
      for (int i = 0; i < n; ++i) side[static_cast<size_t>(i)] = 0;
      SideFit sf;
      if (side_pass0(L, xv, sf)) (void)side_passes(L, sp, 0, fl, true, xv, sf, side.data(), -1);
      if (side_pass0(R, xv, sf)) (void)side_passes(R, sp, fr, n, false, xv, sf, side.data(), 1);
      yv = horizon32;
    } else {
      fit(xv, al, ar, yv);  // restores the sides of the best split
    }
    if (side_ok(-1) && side_ok(1) && al <= -p.min_slope && ar >= p.min_slope && yv < 23.0f) {
      out.left = BoundaryLine{al, yv - al * xv, 0, true};
      out.right = BoundaryLine{ar, yv - ar * xv, 0, true};
    }
  }
  if (!out.left.valid) {
    // One side alone: its own line, through the orientation line at its own height.
    xv = out.orientation_col;
    assign(xv);
    for (int sd : {-1, 1}) {
      double sxx = 0, sxy = 0, sx1 = 0, sy1 = 0;
      int cnt = 0;
      for (int i = 0; i < n; ++i) {
        if (side[static_cast<size_t>(i)] != sd) continue;
        const double X = px[static_cast<size_t>(i)], Y = py[static_cast<size_t>(i)];
        sxx += X * X;
        sxy += X * Y;
        sx1 += X;
        sy1 += Y;
        ++cnt;
      }
      const double den = cnt * sxx - sx1 * sx1;
      if (cnt < 2 || std::fabs(den) < 1e-9) continue;
      const float a = static_cast<float>((cnt * sxy - sx1 * sy1) / den);
      const float b = static_cast<float>((sy1 - a * sx1) / cnt);
      const bool slope_ok = sd < 0 ? a <= -p.min_slope : a >= p.min_slope;
      if (!side_ok(sd) || !slope_ok) continue;
      BoundaryLine& l = sd < 0 ? out.left : out.right;
      l = BoundaryLine{a, b, 0, true};
    }
    if (out.left.valid && out.right.valid) {
      out.right = BoundaryLine{};  // two lines that do not meet on the orientation line: keep neither pair
      out.left = BoundaryLine{};
    }
  }
  for (int sd : {-1, 1}) {
    BoundaryLine& l = sd < 0 ? out.left : out.right;
    if (!l.valid) continue;
    for (int i = 0; i < n; ++i) l.n_points += side[static_cast<size_t>(i)] == sd ? 1 : 0;
  }
  if (out.left.valid || out.right.valid) {
    out.vp_valid = true;
    out.vp_x = xv;
    out.vp_y = out.left.valid ? out.left.a * xv + out.left.b : out.right.a * xv + out.right.b;
  }
  // 4. Width and lateral position.
  if (out.left.valid && out.right.valid && floor.valid) {
    out.metric_valid = corridor_width_lateral(out.left, out.right, out.vp_y, floor, out.width_m, out.lateral_m);
  }
  return {};
}

#define LRNAV_INSTANTIATE(W, H)                                                                              \
  template Status corridor_geometry<W, H>(const Frame<W, H>&, const GeometryColumns&, const FloorHomography&, \
                                          const GeometryParams&, CorridorGeometry&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
