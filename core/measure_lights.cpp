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
ColumnEstimate measure_lights(const Frame<W, H>& f, const FrameStats& st, const LightsParams& p) {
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
      break;
    }
    cum += c;
  }
  e.col = to_col32<W>(col);
  e.confidence = sep / 128.0f > 1.0f ? 1.0f : sep / 128.0f;
  e.valid = true;
  return e;
}

#define LRNAV_INSTANTIATE(W, H)                                     \
  template TwoMeans two_means<W, H>(const Frame<W, H>&, int);       \
  template ColumnEstimate measure_lights<W, H>(const Frame<W, H>&, const FrameStats&, const LightsParams&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
