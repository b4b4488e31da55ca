// SPDX-License-Identifier: MIT
#include "core/measure_lights.h"

#include <array>

#include "core/frame_sizes.h"
#include "core/simd4.h"

namespace lrnav {

namespace {
// Smallest and largest grey level of the first n pixels (n a multiple of 16), sixteen at a
// time (pminub / pmaxub on SSE2, umin / umax on NEON).
inline void min_max_u8(const uint8_t* p, int n, int& lo, int& hi) {
  using simd::u8x16;
  u8x16 mn, mx;
  __builtin_memcpy(&mn, p, sizeof mn);
  mx = mn;
  for (int i = 16; i < n; i += 16) {
    u8x16 v;
    __builtin_memcpy(&v, p + i, sizeof v);
    mn = v < mn ? v : mn;
    mx = v > mx ? v : mx;
  }
  int a = 255, b = 0;
  for (int l = 0; l < 16; ++l) {
    a = mn[l] < a ? mn[l] : a;
    b = mx[l] > b ? mx[l] : b;
  }
  lo = a;
  hi = b;
}

// Bit x of mask[y] is set when pixel (x, y) of the first `rows` rows is >= thr (thr <= 255):
// sixteen compares at a time, the 0/1 bytes of every eight pixels gathered into one byte by
// a multiplication (the byte sum of (b_i << i) is below 256, so no carries cross bytes).
template <int W>
void bright_masks(const uint8_t* px, int rows, int thr, uint64_t* mask) {
  using simd::u8x16;
  static_assert(W % 8 == 0 && W <= 64, "a row is at most one 64-bit mask of whole bytes");
  const u8x16 t = u8x16{} + static_cast<uint8_t>(thr);
  const u8x16 bit = {1, 2, 4, 8, 16, 32, 64, 128, 1, 2, 4, 8, 16, 32, 64, 128};
  const int n = rows * W;
  uint8_t bits[64 * 48 / 2 + 16];
  for (int i = 0; i < n; i += 16) {
    u8x16 v;
    __builtin_memcpy(&v, px + i, sizeof v);
    const u8x16 b = reinterpret_cast<u8x16>(v >= t) & bit;
    __builtin_memcpy(bits + i, &b, sizeof b);
  }
  for (int y = 0; y < rows; ++y) {
    uint64_t m = 0;
    for (int j = 0; j < W / 8; ++j) {
      uint64_t q;
      __builtin_memcpy(&q, bits + y * W + 8 * j, sizeof q);
      m |= ((q * 0x0101010101010101ull) >> 56) << (8 * j);
    }
    mask[y] = m;
  }
}
}  // namespace

namespace {
// Number and sum of the first n pixels below thr (1 <= thr <= 255): sixteen compares at a
// time; the counts in byte lanes and the sums in uint16 lanes (at most n / 16 values of at
// most 255 per lane: 1 530 for the 64x48 upper half), totalled at the end.
struct CountSum {
  uint32_t n = 0, s = 0;
};
inline CountSum count_sum_below(const uint8_t* p, int n, int thr) {
  using simd::u8x16;
  using simd::u16x8;
  const int n16 = n & ~15;
  const u8x16 t = u8x16{} + static_cast<uint8_t>(thr), z{};
  u8x16 cnt{};
  u16x8 s_lo{}, s_hi{};
  for (int i = 0; i < n16; i += 16) {
    u8x16 v;
    __builtin_memcpy(&v, p + i, sizeof v);
    const u8x16 lt = reinterpret_cast<u8x16>(v < t);
    cnt -= lt;
    const u8x16 m = v & lt;
    s_lo += reinterpret_cast<u16x8>(
        __builtin_shufflevector(m, z, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23));
    s_hi += reinterpret_cast<u16x8>(
        __builtin_shufflevector(m, z, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31));
  }
  CountSum r;
  for (int l = 0; l < 16; ++l) r.n += cnt[l];
  const u16x8 s8 = s_lo + s_hi;  // each lane at most n / 8 * 255 (12 240 at 64x48)
  for (int l = 0; l < 8; ++l) r.s += s8[l];
  for (int i = n16; i < n; ++i)
    if (p[i] < thr) { ++r.n; r.s += p[i]; }
  return r;
}
}  // namespace

template <int W, int H>
TwoMeans two_means(const Frame<W, H>& f, int rows) {
  // Each iteration needs the count and the sum of the levels below the boundary: counted by
  // vector compares over the rows (a few iterations; cheaper than a 256-level histogram and
  // its prefix sums at these frame sizes).
  static_assert(W * H / 2 / 16 * 255 < 65536, "the uint16 lanes of count_sum_below cannot overflow");
  const uint8_t* px = f.px.data();
  const int n_px = rows * W;
  int lo = 255, hi = 0;
  const int n16 = n_px & ~15;
  if (n16 > 0) min_max_u8(px, n16, lo, hi);
  for (int i = n16; i < n_px; ++i) {
    lo = px[i] < lo ? px[i] : lo;
    hi = px[i] > hi ? px[i] : hi;
  }
  TwoMeans t;
  t.dark = static_cast<float>(lo);
  t.bright = static_cast<float>(hi);
  if (hi <= lo) { t.threshold = 256; return t; }
  const CountSum all = count_sum_below(px, n_px, hi + 1 > 255 ? 255 : hi + 1);
  const uint32_t n = static_cast<uint32_t>(n_px);
  uint32_t s = all.s;
  if (hi == 255) {  // the compare above left out the pixels at 255
    s += 255u * (n - all.n);
  }
  for (int it = 0; it < 32; ++it) {
    // Boundary: a level goes to the nearer centre; ties go to the dark cluster.
    const int thr = static_cast<int>((t.dark + t.bright) * 0.5f) + 1;
    if (thr <= lo || thr > hi) { t.threshold = thr; break; }  // one cluster empty
    const CountSum below = count_sum_below(px, n_px, thr);
    const uint32_t n0 = below.n, s0 = below.s, n1 = n - n0, s1 = s - s0;
    if (n0 == 0 || n1 == 0) { t.threshold = thr; break; }
    const float d = static_cast<float>(s0) / static_cast<float>(n0);
    const float b = static_cast<float>(s1) / static_cast<float>(n1);
    const bool done = d == t.dark && b == t.bright;
    t.dark = d;
    t.bright = b;
    t.threshold = thr;
    if (done) break;
  }
  t.threshold = static_cast<int>((t.dark + t.bright) * 0.5f) + 1;
  return t;
}

template <int W, int H>
ColumnEstimate measure_lights(const Frame<W, H>& f, const FrameStats& st, const LightsParams& p,
                              float horizon_row) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  constexpr int kRows = H / 2;
  constexpr int kN = kRows * W;
  const TwoMeans tm = two_means(f, kRows);
  const float sep = tm.bright - tm.dark;
  if (sep < static_cast<float>(p.min_separation)) return e;
  // Bright pixels, then their 8-connected components: the bright runs of each row, joined
  // by union-find when they touch a run of the row above (overlap within one column). The
  // root of a component is its first run in row-major order, so the components are visited
  // in the order of their first pixel, as a flood fill started row by row would.
  constexpr int kMaxRuns = kRows * (W / 2 + 1);
  std::array<int16_t, kMaxRuns> ry, rx0, rx1, parent, next;
  const int thr = tm.threshold;
  auto find = [&parent](int i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  // The bright pixels of each row as a bit mask (whole 16-byte groups of the frame: the
  // rows below the upper half are compared too, and ignored).
  static_assert((kRows * W + 15) / 16 * 16 <= W * H, "the compares stay inside the frame");
  std::array<uint64_t, kRows> bright{};
  if (thr <= 255) bright_masks<W>(f.px.data(), kRows, thr, bright.data());
  int nr = 0, prev0 = 0, prev1 = 0;  // runs of the row above: [prev0, prev1)
  for (int y = 0; y < kRows; ++y) {
    uint64_t m = bright[y];
    const int cur0 = nr;
    while (m != 0) {
      const int x0 = __builtin_ctzll(m);
      const uint64_t rest = ~(m >> x0);
      const int len = rest != 0 ? __builtin_ctzll(rest) : 64 - x0;
      const int x1 = x0 + len - 1;
      m = x1 >= 63 ? 0 : m & (~0ull << (x1 + 1));
      ry[nr] = static_cast<int16_t>(y);
      rx0[nr] = static_cast<int16_t>(x0);
      rx1[nr] = static_cast<int16_t>(x1);
      parent[nr] = static_cast<int16_t>(nr);
      for (int q = prev0; q < prev1; ++q) {
        if (rx0[q] > x1 + 1 || rx1[q] < x0 - 1) continue;
        const int a = find(q), b = find(nr);
        if (a != b) parent[a > b ? a : b] = static_cast<int16_t>(a < b ? a : b);
      }
      ++nr;
    }
    prev0 = cur0;
    prev1 = nr;
  }
  // Per component: pixel count, whether it reaches the last row, and its runs in order.
  std::array<int16_t, kMaxRuns> size{}, tail{};
  std::array<bool, kMaxRuns> touches{};
  for (int i = 0; i < nr; ++i) {
    const int c = find(i);
    parent[i] = static_cast<int16_t>(c);
    size[c] = static_cast<int16_t>(size[c] + rx1[i] - rx0[i] + 1);
    if (ry[i] == kRows - 1) touches[c] = true;
    next[i] = -1;
    if (c != i) next[tail[c]] = static_cast<int16_t>(i);
    tail[c] = static_cast<int16_t>(i);
  }
  const int max_blob = p.max_blob_pixels > 0 ? p.max_blob_pixels : (W * H) / 48;
  std::array<float, W> cnt{};
  float total = 0.0f;
  // Blob centroids (x, y) and sizes, for the line fit to the horizon.
  constexpr int kMaxBlobs = 32;
  std::array<float, kMaxBlobs> bx{}, by{}, bw{};  // blob centroid and size
  int blobs = 0;
  for (int c = 0; c < nr; ++c) {
    // A light: a compact blob on the ceiling, not a wall (walls reach down to the horizon).
    if (parent[c] != c || touches[c] || size[c] > max_blob) continue;
    float sx = 0.0f, sy = 0.0f, sn = 0.0f;
    for (int run = c; run >= 0; run = next[run])
      for (int x = rx0[run], y = ry[run]; x <= rx1[run]; ++x) {
        if (p.ullman_contrast) {
          // Mean of the darker half of the neighbours inside the frame.
          std::array<int, 8> nb{};
          int n = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (dx == 0 && dy == 0) continue;
              const int xx = x + dx, yy = y + dy;
              if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
              nb[n++] = f.at(xx, yy);
            }
          for (int a2 = 1; a2 < n; ++a2)
            for (int b2 = a2; b2 > 0 && nb[b2] < nb[b2 - 1]; --b2) { const int t = nb[b2]; nb[b2] = nb[b2 - 1]; nb[b2 - 1] = t; }
          const int half = n / 2 > 0 ? n / 2 : 1;
          int s2 = 0;
          for (int a2 = 0; a2 < half; ++a2) s2 += nb[a2];
          const float m = static_cast<float>(s2) / static_cast<float>(half);
          const float iv = static_cast<float>(f.at(x, y));
          if ((iv - m) / (iv + m + 1e-3f) < p.min_local_contrast) continue;
        }
        cnt[x] += 1.0f;
        total += 1.0f;
        sx += static_cast<float>(x);
        sy += static_cast<float>(y);
        sn += 1.0f;
      }
    if (sn > 0.0f && blobs < kMaxBlobs) {
      bx[blobs] = sx / sn;
      by[blobs] = sy / sn;
      bw[blobs] = sn;
      ++blobs;
    }
  }
  if (total <= 0.0f) return e;
  if (total > p.max_bright_fraction * static_cast<float>(kN)) return e;
  // Continuous median: each column's pixels spread uniformly over [x - 1/2, x + 1/2].
  const float half = 0.5f * total;
  float cum = 0.0f, col = 0.0f;
  for (int x = 0; x < W; ++x) {
    const float c = cnt[x];
    if (c > 0.0f && cum + c >= half) {
      col = static_cast<float>(x) - 0.5f + (half - cum) / c;
      if (cum + c == half) {
        // Exactly half on each side (two rows of lamps): the middle of the gap between them.
        int x2 = x + 1;
        while (x2 < W && cnt[x2] == 0.0f) ++x2;
        if (x2 < W) col = 0.5f * ((static_cast<float>(x) + 0.5f) + (static_cast<float>(x2) - 0.5f));
      }
      break;
    }
    cum += c;
  }
  // Lamps in a row along the corridor lie on a line through the vanishing point, so the
  // column where that line crosses the horizon is the heading, free of the lateral offset
  // that moves the median. Robust line: of the lines through two blobs at least 1.5 rows
  // apart, the one with the most blob weight within 1 pixel, refitted by weighted least
  // squares on its inliers: col = a + b (y_h - y); a is the estimate.
  const float yh = horizon_row < 0.0f ? 0.5f * static_cast<float>(H - 1) : horizon_row;
  float best_support = 0.0f, best_a = 0.0f;
  bool have_line = false;
  for (int i = 0; p.horizon_fit && i < blobs; ++i)
    for (int j = i + 1; j < blobs; ++j) {
      const float dy = by[i] - by[j];
      if (dy < 1.5f && dy > -1.5f) continue;
      const float b = (bx[i] - bx[j]) / (by[j] - by[i]);  // d col / d (y_h - y)
      const float a = bx[i] - b * (yh - by[i]);
      float support = 0.0f;
      for (int k = 0; k < blobs; ++k) {
        const float r = bx[k] - (a + b * (yh - by[k]));
        if (r < 1.0f && r > -1.0f) support += bw[k];
      }
      if (support > best_support) { best_support = support; best_a = a; have_line = true;
        // Weighted least squares on the inliers.
        float s0 = 0, s1 = 0, s2 = 0, t0 = 0, t1 = 0;
        for (int k = 0; k < blobs; ++k) {
          const float r = bx[k] - (a + b * (yh - by[k]));
          if (r >= 1.0f || r <= -1.0f) continue;
          const float u = yh - by[k];
          s0 += bw[k]; s1 += bw[k] * u; s2 += bw[k] * u * u; t0 += bw[k] * bx[k]; t1 += bw[k] * bx[k] * u;
        }
        const float den = s0 * s2 - s1 * s1;
        if (den > 1e-3f) best_a = (t0 * s2 - s1 * t1) / den;
      }
    }
  if (p.horizon_fit && have_line && best_support >= 0.5f * total && best_a > -0.5f &&
      best_a < static_cast<float>(W) - 0.5f)
    col = best_a;
  e.col = to_col32<W>(col);
  e.confidence = sep / 128.0f > 1.0f ? 1.0f : sep / 128.0f;
  e.valid = true;
  return e;
}

#define LRNAV_INSTANTIATE(W, H)                                     \
  template TwoMeans two_means<W, H>(const Frame<W, H>&, int);       \
  template ColumnEstimate measure_lights<W, H>(const Frame<W, H>&, const FrameStats&, const LightsParams&, float);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
