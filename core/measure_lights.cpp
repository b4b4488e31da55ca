// SPDX-License-Identifier: MIT
#include "core/measure_lights.h"

#include <array>

#include "core/frame_sizes.h"

namespace lrnav {

template <int W, int H>
TwoMeans two_means(const Frame<W, H>& f, int rows) {
  std::array<uint16_t, 256> hist{};
  int lo = 255, hi = 0;
  for (int y = 0; y < rows; ++y) {
    const uint8_t* r = f.row(y);
    for (int x = 0; x < W; ++x) {
      ++hist[r[x]];
      lo = r[x] < lo ? r[x] : lo;
      hi = r[x] > hi ? r[x] : hi;
    }
  }
  TwoMeans t;
  t.dark = static_cast<float>(lo);
  t.bright = static_cast<float>(hi);
  if (hi <= lo) { t.threshold = 256; return t; }
  for (int it = 0; it < 32; ++it) {
    // Boundary: a level goes to the nearer centre; ties go to the dark cluster.
    const int thr = static_cast<int>((t.dark + t.bright) * 0.5f) + 1;
    uint32_t n0 = 0, n1 = 0, s0 = 0, s1 = 0;
    for (int v = 0; v < 256; ++v) {
      if (v < thr) { n0 += hist[v]; s0 += hist[v] * static_cast<uint32_t>(v); }
      else { n1 += hist[v]; s1 += hist[v] * static_cast<uint32_t>(v); }
    }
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
  // Bright pixels, then their 8-connected components (iterative flood fill, fixed stack).
  std::array<int8_t, kN> label{};  // 0 dark, 1 bright unvisited, 2 kept light, 3 rejected
  for (int y = 0; y < kRows; ++y)
    for (int x = 0; x < W; ++x) label[y * W + x] = f.at(x, y) >= tm.threshold ? 1 : 0;
  std::array<int16_t, kN> stack{}, comp{};
  const int max_blob = p.max_blob_pixels > 0 ? p.max_blob_pixels : (W * H) / 48;
  std::array<float, W> cnt{};
  float total = 0.0f;
  // Blob centroids (x, y) and sizes, for the line fit to the horizon.
  constexpr int kMaxBlobs = 32;
  std::array<float, kMaxBlobs> bx{}, by{}, bw{};  // blob centroid and size
  int blobs = 0;
  for (int start = 0; start < kN; ++start) {
    if (label[start] != 1) continue;
    int sp = 0, nc = 0;
    bool touches_horizon = false;
    stack[sp++] = static_cast<int16_t>(start);
    label[start] = 3;
    while (sp > 0) {
      const int i = stack[--sp];
      comp[nc++] = static_cast<int16_t>(i);
      const int x = i % W, y = i / W;
      if (y == kRows - 1) touches_horizon = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= W || yy >= kRows) continue;
          const int j = yy * W + xx;
          if (label[j] != 1) continue;
          label[j] = 3;
          stack[sp++] = static_cast<int16_t>(j);
        }
    }
    // A light: a compact blob on the ceiling, not a wall (walls reach down to the horizon).
    if (touches_horizon || nc > max_blob) continue;
    float sx = 0.0f, sy = 0.0f, sn = 0.0f;
    for (int k = 0; k < nc; ++k) {
      const int i = comp[k];
      const int x = i % W, y = i / W;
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
      label[i] = 2;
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
  for (int i = 0; i < blobs; ++i)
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
